#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "utto/core/error.hpp"
#include "utto/synth/mesh_builder.hpp"

namespace {

using utto::core::Scene;
using utto::synth::MeshBuilder;
using utto::synth::Rect2;

double Area(const utto::core::Scene& s) {
    double a = 0.0;
    for (Eigen::Index f = 0; f < s.faces.rows(); ++f) {
        const Eigen::Vector3f p0 = s.positions.row(s.faces(f, 0)),
                              p1 = s.positions.row(s.faces(f, 1)),
                              p2 = s.positions.row(s.faces(f, 2));
        a += 0.5 * static_cast<double>((p1 - p0).cross(p2 - p0).norm());
    }
    return a;
}

// Every triangle's geometric normal agrees with the stored vertex normals (outward faces).
void ExpectWindingMatchesNormals(const utto::core::Scene& s) {
    for (Eigen::Index f = 0; f < s.faces.rows(); ++f) {
        const Eigen::Vector3f p0 = s.positions.row(s.faces(f, 0)),
                              p1 = s.positions.row(s.faces(f, 1)),
                              p2 = s.positions.row(s.faces(f, 2));
        const Eigen::Vector3f n = (p1 - p0).cross(p2 - p0);
        const Eigen::Vector3f vn = s.normals.row(s.faces(f, 0));
        ASSERT_GT(n.dot(vn), 0.0F) << "face " << f;
    }
}

TEST(MeshBuilder, BoxHasAreaLabelsAndOutwardFaces) {
    MeshBuilder mb(10.0);
    mb.SetLabel(7, 3);
    mb.AddBox({0, 0, 0}, {1, 2, 3});
    const utto::core::Scene s = mb.Build();
    EXPECT_EQ(s.faces.rows(), 12);
    EXPECT_NEAR(Area(s), 2 * (1 * 2 + 1 * 3 + 2 * 3), 1e-5);
    ExpectWindingMatchesNormals(s);
    for (double l : s.scalars.at("label")) EXPECT_EQ(l, 7);
    for (double l : s.face_scalars.at("instance")) EXPECT_EQ(l, 3);
}

TEST(MeshBuilder, SubdivisionBoundsEdgesAndKeepsArea) {
    MeshBuilder mb(0.25);
    mb.AddBox({0, 0, 0}, {1, 0.5, 0.3}, false);
    const utto::core::Scene s = mb.Build();
    EXPECT_NEAR(Area(s), 1 * 0.5 + 2 * (1 * 0.3 + 0.5 * 0.3), 1e-5);
    for (Eigen::Index f = 0; f < s.faces.rows(); ++f) {
        for (int k = 0; k < 3; ++k) {
            const Eigen::Vector3f a = s.positions.row(s.faces(f, k)),
                                  b = s.positions.row(s.faces(f, (k + 1) % 3));
            EXPECT_LE((a - b).norm(), 0.25F * std::sqrt(2.0F) + 1e-5F);
        }
    }
    ExpectWindingMatchesNormals(s);
}

TEST(MeshBuilder, RegionCutsHoles) {
    MeshBuilder mb(0.5);
    mb.SetLabel(1, 1);
    mb.AddRegion({0, 0, 0}, {1, 0, 0}, {0, 0, 1}, {0.0, 4.0}, {0.0, 3.0}, nullptr,
                 {Rect2{1.0, 0.0, 1.9, 2.1}, Rect2{2.5, 1.0, 3.5, 2.0}}, {0, 1, 0});
    const utto::core::Scene s = mb.Build();
    EXPECT_NEAR(Area(s), 12.0 - 0.9 * 2.1 - 1.0 * 1.0, 1e-5);
    ExpectWindingMatchesNormals(s);
    // No triangle centroid inside a hole.
    for (Eigen::Index f = 0; f < s.faces.rows(); ++f) {
        const Eigen::Vector3f c = (s.positions.row(s.faces(f, 0)) + s.positions.row(s.faces(f, 1)) +
                                   s.positions.row(s.faces(f, 2))) /
                                  3.0F;
        EXPECT_FALSE(c.x() > 1.0F && c.x() < 1.9F && c.z() < 2.1F);
        EXPECT_FALSE(c.x() > 2.5F && c.x() < 3.5F && c.z() > 1.0F && c.z() < 2.0F);
    }
}

TEST(MeshBuilder, QuadSpansItsEdgeVectors) {
    MeshBuilder mb(0.3);
    mb.AddQuad({1, 2, 3}, {0.5, 0, 0}, {0, 0, 2.0}, {0, -1, 0});
    const utto::core::Scene s = mb.Build();
    EXPECT_NEAR(Area(s), 1.0, 1e-5);
    const Eigen::Vector3f lo = s.positions.colwise().minCoeff(),
                          hi = s.positions.colwise().maxCoeff();
    EXPECT_TRUE(lo.isApprox(Eigen::Vector3f(1, 2, 3)));
    EXPECT_TRUE(hi.isApprox(Eigen::Vector3f(1.5F, 2, 5)));
    ExpectWindingMatchesNormals(s);
}

TEST(MeshBuilder, CylinderApproachesAnalyticArea) {
    MeshBuilder mb(0.1);
    mb.AddCylinder(0.0, 0.0, 0.5, 0.0, 1.0, 64);
    const utto::core::Scene s = mb.Build();
    const double analytic = 2 * std::numbers::pi * 0.5 * 1.0 + 2 * std::numbers::pi * 0.25;
    EXPECT_NEAR(Area(s), analytic, 0.01 * analytic);
    EXPECT_LT(Area(s), analytic);
}

TEST(MeshBuilder, RejectsNonPositiveEdge) {
    EXPECT_THROW(MeshBuilder(0.0), utto::core::ConfigError);
}

}  // namespace

// ScannedSurface against areas worked out by hand: one camera at the origin looking down +z at a
// 2 x 2 m wall 2 m away with a 0.5 x 0.5 m panel 1 m away in front of it. The camera sees the wall
// between y = +-0.829 m (its vertical half field of view at 2 m: 2 * 239.5 / 577.6), less the
// panel's 1 x 1 m shadow, and all of the panel; a wall beyond the sensor's range, a wall behind
// the camera and one seen edge-on are not kept. Labels stay exact through the split.
#include <gtest/gtest.h>

#include <cmath>

#include "utto/core/error.hpp"
#include "utto/synth/mesh_builder.hpp"
#include "utto/synth/scanned_surface.hpp"

namespace {

using namespace utto::synth;

double Area(const utto::core::Scene& s, int label) {
    double a = 0.0;
    for (Eigen::Index f = 0; f < s.faces.rows(); ++f) {
        if (static_cast<int>(s.face_scalars.at("label")[static_cast<size_t>(f)]) != label) continue;
        const Eigen::Vector3f p = s.positions.row(s.faces(f, 0)),
                              q = s.positions.row(s.faces(f, 1)),
                              r = s.positions.row(s.faces(f, 2));
        a += 0.5 * static_cast<double>((q - p).cross(r - p).norm());
    }
    return a;
}

utto::core::Scene RoomScene() {
    MeshBuilder mb(1.0);  // coarse faces: ScannedSurface splits them itself
    mb.SetLabel(1, 1);    // the wall, facing the camera
    mb.AddQuad({-1, -1, 2}, {2, 0, 0}, {0, 2, 0}, {0, 0, -1});
    mb.SetLabel(2, 2);  // the panel in front of it
    mb.AddQuad({-0.25, -0.25, 1}, {0.5, 0, 0}, {0, 0.5, 0}, {0, 0, -1});
    mb.SetLabel(3, 3);  // beyond the 4.5 m range, off to the side (no occlusion by the wall)
    mb.AddQuad({2.0, -0.2, 4.8}, {0.4, 0, 0}, {0, 0.4, 0}, {0, 0, -1});
    mb.SetLabel(4, 4);  // behind the camera
    mb.AddQuad({-1, -1, -2}, {2, 0, 0}, {0, 2, 0}, {0, 0, 1});
    mb.SetLabel(5, 5);  // edge-on: the plane x = 0.1 seen at 86-87 degrees from its normal
    mb.AddQuad({0.1, 0.3, 1.5}, {0, 0, 0.4}, {0, 0.2, 0}, {-1, 0, 0});
    return mb.Build();
}

TEST(ScannedSurface, KeepsWhatTheCameraSees) {
    const utto::core::Scene mesh = RoomScene();
    ScannedOptions o;
    o.max_edge_m = 0.02;
    o.render_width = 640;
    const std::vector<Eigen::Isometry3d> poses{Eigen::Isometry3d::Identity()};
    const utto::core::Scene seen =
        ScannedSurface(mesh, poses, utto::render::PinholeIntrinsics{}, o);
    const double band = 2.0 * 2.0 * 239.5 / 577.6;  // the wall's visible height
    EXPECT_NEAR(Area(seen, 1), 2.0 * band - 1.0, 0.08);
    EXPECT_NEAR(Area(seen, 2), 0.25, 0.02);
    EXPECT_EQ(Area(seen, 3), 0.0);
    EXPECT_EQ(Area(seen, 4), 0.0);
    EXPECT_EQ(Area(seen, 5), 0.0);
    // Every piece's vertices carry its face's label.
    ASSERT_EQ(seen.scalars.at("label").size(), static_cast<size_t>(seen.positions.rows()));
    for (Eigen::Index f = 0; f < seen.faces.rows(); ++f)
        for (int k = 0; k < 3; ++k)
            EXPECT_EQ(seen.scalars.at("label")[static_cast<size_t>(seen.faces(f, k))],
                      seen.face_scalars.at("label")[static_cast<size_t>(f)]);
    // No piece is longer than the bound on any edge.
    double longest = 0.0;
    for (Eigen::Index f = 0; f < seen.faces.rows(); ++f)
        for (int k = 0; k < 3; ++k)
            longest = std::max(longest,
                               static_cast<double>((seen.positions.row(seen.faces(f, k)) -
                                                    seen.positions.row(seen.faces(f, (k + 1) % 3)))
                                                       .norm()));
    EXPECT_LE(longest, 0.02 + 1e-6);
}

TEST(ScannedSurface, SecondViewAddsTheShadow) {
    // A second camera 1 m to the right, turned to look at the wall's centre, sees into the shadow.
    const utto::core::Scene mesh = RoomScene();
    ScannedOptions o;
    o.max_edge_m = 0.05;
    Eigen::Isometry3d side = Eigen::Isometry3d::Identity();
    side.translation() = Eigen::Vector3d(1.2, 0, 0);
    side.linear() =
        Eigen::AngleAxisd(-std::atan2(1.2, 2.0), Eigen::Vector3d::UnitY()).toRotationMatrix();
    const double one = Area(
        ScannedSurface(mesh, {Eigen::Isometry3d::Identity()}, utto::render::PinholeIntrinsics{}, o),
        1);
    const double two = Area(ScannedSurface(mesh, {Eigen::Isometry3d::Identity(), side},
                                           utto::render::PinholeIntrinsics{}, o),
                            1);
    EXPECT_GT(two, one + 0.3);
}

TEST(ScannedSurface, Validated) {
    const utto::core::Scene mesh = RoomScene();
    ScannedOptions o;
    o.max_edge_m = 0.0;
    EXPECT_THROW(ScannedSurface(mesh, {}, utto::render::PinholeIntrinsics{}, o),
                 utto::core::ConfigError);
    o = ScannedOptions{};
    o.max_depth_m = 0.3;
    EXPECT_THROW(ScannedSurface(mesh, {}, utto::render::PinholeIntrinsics{}, o),
                 utto::core::ConfigError);
    EXPECT_THROW(ScannedSurface(utto::core::Scene{}, {}, utto::render::PinholeIntrinsics{}),
                 utto::core::Error);
}

}  // namespace

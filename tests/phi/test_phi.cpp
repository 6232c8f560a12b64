// phi_v on hand-made scenes: z-buffer visibility against the analytic shadow of an occluder
// (mesh and point cloud), back-projection of a patch-index encoder, and the run's outputs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "../common/temp_dir.hpp"
#include "utto/core/error.hpp"
#include "utto/io/npy.hpp"
#include "utto/io/ply.hpp"
#include "utto/io/provenance.hpp"
#include "utto/pipelines/phi.hpp"
#include "utto/pipelines/phi_run.hpp"
#include "utto/synth/mesh_builder.hpp"

namespace {

using namespace utto;
using pipelines::PhiOptions;

/// patch feature = 1 + its patch index, on an 8 x 10 grid.
class PatchIndexEncoder : public models::ImageEncoder {
  public:
    [[nodiscard]] models::PatchFeatures Encode(const models::RgbImage& image) const override {
        models::PatchFeatures f;
        f.grid_h = 8;
        f.grid_w = 10;
        f.image_h = image.height;
        f.image_w = image.width;
        f.features.resize(80, 1);
        for (int i = 0; i < 80; ++i) f.features(i, 0) = 1.0f + static_cast<float>(i);
        return f;
    }
    [[nodiscard]] std::string Describe() const override { return "patch index"; }
};

/// A 6 x 6 x 3 m box room around the origin and a 1 x 0.8 m panel at x = 1.5 (instance 2).
core::Scene BoxRoom() {
    synth::MeshBuilder mb(0.1);
    mb.SetLabel(1, 1);
    mb.AddBox({-3, -3, 0}, {3, 3, 3});
    mb.SetLabel(40, 2);
    mb.AddQuad({1.5, -0.5, 1.0}, {0, 1, 0}, {0, 0, 0.8}, {-1, 0, 0});
    return mb.Build();
}

/// Camera at (0, 0, 1.4) looking along +x (OpenCV axes).
Eigen::Isometry3d LookAlongX() {
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear().col(0) = Eigen::Vector3d(0, -1, 0);
    pose.linear().col(1) = Eigen::Vector3d(0, 0, -1);
    pose.linear().col(2) = Eigen::Vector3d(1, 0, 0);
    pose.translation() = Eigen::Vector3d(0, 0, 1.4);
    return pose;
}

/// Checks visibility on the wall x = 3 against the panel's analytic shadow, with a margin.
/// `edge` skips wall vertices that close to floor or ceiling (point discs of the floor cover them).
void CheckShadow(const core::Scene& scene, const core::MatrixXfR& phi, double margin,
                 int64_t percent, double edge) {
    int64_t shadow = 0, shadow_seen = 0, lit = 0, lit_seen = 0, panel = 0, panel_seen = 0;
    const std::vector<double>& inst = scene.scalars.at("instance");
    for (int64_t i = 0; i < scene.NumVertices(); ++i) {
        const Eigen::Vector3f p = scene.positions.row(i);
        const bool seen = phi.row(i).norm() > 0.0f;
        if (inst[i] == 2) {
            ++panel;
            panel_seen += seen;
            continue;
        }
        if (std::abs(p.x() - 3.0f) > 1e-4f || std::abs(p.y()) > 2.7f) continue;
        if (p.z() < edge || p.z() > 3.0 - edge) continue;
        // The ray from (0, 0, 1.4) to (3, y, z) crosses x = 1.5 at (y / 2, 1.4 + (z - 1.4) / 2).
        const double y = p.y() / 2.0, z = 1.4 + (p.z() - 1.4) / 2.0;
        const double inside = std::min({0.5 - std::abs(y), z - 1.0, 1.8 - z});  // > 0: occluded
        if (inside > margin / 2) {
            ++shadow;
            shadow_seen += seen;
        } else if (inside < -margin / 2) {
            ++lit;
            lit_seen += seen;
        }
    }
    ASSERT_GT(shadow, 20);
    ASSERT_GT(lit, 500);
    EXPECT_EQ(shadow_seen, 0) << "of " << shadow << " vertices behind the panel";
    EXPECT_GE(lit_seen, lit * percent / 100) << "of " << lit << " vertices in front";
    EXPECT_GE(panel_seen, panel * percent / 100) << "of " << panel << " panel vertices";
}

TEST(Phi, MeshVisibilityMatchesTheOccludersShadow) {
    const core::Scene scene = BoxRoom();
    const PatchIndexEncoder enc;
    const auto r =
        pipelines::ComputeVertexFeaturesFromViews(scene, enc, PhiOptions{}, {LookAlongX()});
    CheckShadow(scene, r.phi, 0.1, 99, 0.0);
}

TEST(Phi, PointCloudVisibilityMatchesTheOccludersShadow) {
    core::Scene points = BoxRoom();
    points.faces.resize(0, 3);
    const PatchIndexEncoder enc;
    const auto r =
        pipelines::ComputeVertexFeaturesFromViews(points, enc, PhiOptions{}, {LookAlongX()});
    EXPECT_GT(r.splat_radius_m, 1.5 * 0.02);  // 1.5 x the median spacing
    EXPECT_LT(r.splat_radius_m, 1.5 * 0.11);
    CheckShadow(points, r.phi, 0.5, 99, 0.25);  // discs widen the shadow by about their radius
}

TEST(Phi, EachVertexReceivesTheDenseFeatureAtItsPixel) {
    // The encoder's feature is 1 + its patch's index i * 10 + j on an 8 x 10 grid: linear in the
    // patch's row and column, so the bilinear read between patch centres is 1 + 10 gy + gx at the
    // vertex's position in patch units (clamped to the outermost centres).
    const core::Scene scene = BoxRoom();
    const PatchIndexEncoder enc;
    PhiOptions o;
    const Eigen::Isometry3d pose = LookAlongX();
    const auto r = pipelines::ComputeVertexFeaturesFromViews(scene, enc, o, {pose});
    ASSERT_EQ(r.phi.cols(), 1);
    const double f = 0.5 * o.width / std::tan(0.5 * o.hfov_deg * M_PI / 180.0);
    int64_t checked = 0;
    for (int64_t i = 0; i < scene.NumVertices(); ++i) {
        if (r.phi(i, 0) == 0.0f) continue;
        const Eigen::Vector3d q =
            pose.inverse() * scene.positions.row(i).transpose().cast<double>();
        const double uc = f * q.x() / q.z() + 0.5 * (o.width - 1);
        const double vc = f * q.y() / q.z() + 0.5 * (o.height - 1);
        const long u = std::lround(uc), v = std::lround(vc);
        ASSERT_TRUE(u >= 0 && v >= 0 && u < o.width && v < o.height);
        const double gy = std::clamp((vc + 0.5) * 8 / o.height - 0.5, 0.0, 7.0);
        const double gx = std::clamp((uc + 0.5) * 10 / o.width - 0.5, 0.0, 9.0);
        ASSERT_NEAR(r.phi(i, 0), 1.0 + 10.0 * gy + gx, 2e-4 * (1.0 + 10.0 * gy + gx))
            << "vertex " << i;
        ++checked;
    }
    EXPECT_GT(checked, 1000);
    EXPECT_EQ(r.seen_vertices, checked);
    EXPECT_EQ(r.visible_per_view.at(0), checked);
    // Two copies of the view: the mean of two equal features is the feature.
    const auto r2 = pipelines::ComputeVertexFeaturesFromViews(scene, enc, o, {pose, pose});
    EXPECT_EQ((r2.phi - r.phi).norm(), 0.0f);
}

TEST(Phi, PlannedViewsAreInsideTheRoomAndClearOfGeometry) {
    const core::Scene scene = BoxRoom();
    const auto poses = pipelines::PlanPhiViews(scene, PhiOptions{});
    ASSERT_EQ(poses.size(), 12u);
    for (size_t i = 0; i < poses.size(); ++i) {
        const Eigen::Vector3d t = poses[i].translation();
        EXPECT_LT(t.head<2>().norm(), 3.0 - 0.3);
        EXPECT_NEAR(t.z(), 1.4, 1e-5);
        EXPECT_NEAR(poses[i].linear().determinant(), 1.0, 1e-9);
        EXPECT_NEAR(poses[i].linear().col(2).z(), i % 2 == 0 ? -0.5 : std::sin(M_PI / 12), 1e-9);
    }
}

TEST(Phi, OptionsValidate) {
    PhiOptions o;
    o.views = 0;
    EXPECT_THROW(o.Validate(), core::ConfigError);
    o = PhiOptions{};
    o.far_m = o.near_m;
    EXPECT_THROW(o.Validate(), core::ConfigError);
    o = PhiOptions{};
    o.hfov_deg = 180;
    EXPECT_THROW(o.Validate(), core::ConfigError);
}

TEST(Phi, RunWritesNpyAndRecord) {
    utto::testing::TempDir dir;
    io::WritePly(dir.File("room.ply"), BoxRoom());
    pipelines::PhiConfig c;
    c.scene = dir.File("room.ply");
    c.out = dir.File("phi.npy");
    c.phi.views = 4;
    const auto s = pipelines::RunPhi(c);
    const core::MatrixXfR phi = io::ReadNpyMatrix(c.out);
    EXPECT_EQ(phi.rows(), BoxRoom().NumVertices());
    EXPECT_EQ(phi.cols(), 26);
    EXPECT_EQ(s.views, 4);
    const auto record = io::ReadJson(c.out + ".json");
    EXPECT_EQ(record["inputs"][0]["crc32"], io::FileCrc32(c.scene));
    EXPECT_EQ(record["setting"], "private");
    EXPECT_EQ(record["parameters"]["views"], 4);
    EXPECT_EQ(record["views"].size(), 4u);

    c.scene = dir.File("missing.ply");
    c.out = dir.File("phi2.npy");
    EXPECT_THROW((void)pipelines::RunPhi(c), core::Error);
    EXPECT_FALSE(std::filesystem::exists(c.out));
    EXPECT_FALSE(std::filesystem::exists(c.out + ".json"));
}

}  // namespace

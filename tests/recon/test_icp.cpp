// Point-to-plane ICP recovers a known transform between renderings of the analytic room.
#include <gtest/gtest.h>

#include <random>

#include "../common/synthetic_depth.hpp"
#include "utto/core/error.hpp"
#include "utto/recon/icp.hpp"
#include "utto/recon/raycast.hpp"
#include "utto/recon/se3.hpp"

using namespace utto::recon;

TEST(Icp, RecoversKnownTransformAgainstRaycastModel) {
    utto::testing::AnalyticRoom room;
    const Intrinsics k = utto::testing::KinectLike(320);
    TsdfConfig tc;
    tc.voxel_size = 0.01;
    TsdfVolume vol(tc);
    const Eigen::Isometry3d model_pose = utto::testing::OrbitPose(5, 11);
    const DepthImage model_depth = utto::testing::RenderDepth(room, k, model_pose);
    vol.Integrate(model_depth, k, model_pose);
    std::vector<SurfaceMap> model{RaycastSeeded(vol, k, model_pose, model_depth)};
    model.push_back(DownsampleSurface(model[0]));
    model.push_back(DownsampleSurface(model[1]));

    Vector6d xi;
    xi << 0.02, -0.03, 0.015, 0.04, -0.02, 0.03;  // ~2.2 deg, 5.4 cm
    const Eigen::Isometry3d truth = ExpTwist(xi) * model_pose;
    DepthImage d = utto::testing::RenderDepth(room, k, truth);
    std::vector<SurfaceMap> frame;
    for (int l = 0; l < 3; ++l) {
        frame.push_back(DepthToSurface(d, k.Downsampled(l)));
        d = DownsampleDepth(d);
    }
    IcpConfig cfg;
    IcpSummary summary;
    const Eigen::Isometry3d est =
        AlignPointToPlane(frame, model, k, model_pose, model_pose, cfg, summary);
    ASSERT_TRUE(summary.success) << summary.BriefReport();
    const Eigen::Isometry3d err = truth.inverse() * est;
    EXPECT_LT(err.translation().norm(), 0.002) << summary.BriefReport();
    EXPECT_LT(RotationAngle(err) * 180 / M_PI, 0.1) << summary.BriefReport();
    // And it did move: the start was 5 cm / 2 deg away.
    EXPECT_GT((truth.inverse() * model_pose).translation().norm(), 0.04);
}

TEST(Icp, ReportsFailureWithoutModel) {
    const Intrinsics k = utto::testing::KinectLike(80);
    DepthImage d;
    d.width = k.width;
    d.height = k.height;
    d.depth.assign(static_cast<size_t>(k.width * k.height), 1.0f);
    std::vector<SurfaceMap> frame{DepthToSurface(d, k)};
    SurfaceMap empty = frame[0];
    for (auto& v : empty.vertices) v.setConstant(std::numeric_limits<float>::quiet_NaN());
    std::vector<SurfaceMap> model{empty};
    IcpConfig cfg;
    cfg.iterations = {5};
    IcpSummary summary;
    const Eigen::Isometry3d start = Eigen::Isometry3d::Identity();
    const Eigen::Isometry3d est = AlignPointToPlane(frame, model, k, start, start, cfg, summary);
    EXPECT_FALSE(summary.success);
    EXPECT_EQ(summary.message, "too few correspondences");
    EXPECT_TRUE(est.isApprox(start));
}

namespace {

// A wall at z = 2 m in front of a camera at `eye` looking along +z, with Gaussian depth noise.
DepthImage WallDepth(const Intrinsics& k, double eye_z, double sigma, uint64_t seed) {
    DepthImage d;
    d.width = k.width;
    d.height = k.height;
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> noise(0.0, sigma);
    d.depth.resize(static_cast<size_t>(k.width * k.height));
    for (auto& z : d.depth) z = static_cast<float>(2.0 - eye_z + (sigma > 0 ? noise(rng) : 0.0));
    return d;
}

// The wall's model as the tracker sees it: fused once at the identity pose and ray-cast there.
SurfaceMap WallModel(const Intrinsics& k) {
    TsdfConfig tc;
    tc.voxel_size = 0.01;
    TsdfVolume vol(tc);
    const DepthImage depth = WallDepth(k, 0.0, 0.0, 0);
    vol.Integrate(depth, k, Eigen::Isometry3d::Identity());
    return RaycastSeeded(vol, k, Eigen::Isometry3d::Identity(), depth);
}

std::vector<SurfaceMap> Pyramid(DepthImage d, const Intrinsics& k) {
    std::vector<SurfaceMap> out;
    for (int l = 0; l < 3; ++l) {
        out.push_back(DepthToSurface(d, k.Downsampled(l)));
        d = DownsampleDepth(d);
    }
    return out;
}

}  // namespace

// A lone plane constrains only its normal translation and the two tilts: with the degeneracy
// guard the in-plane translation and the rotation about the normal keep the prediction, while
// the constrained translation converges to the truth.
TEST(Icp, PlaneOnlyHoldsTheDegenerateDirections) {
    const Intrinsics k = utto::testing::KinectLike(160);
    const Eigen::Isometry3d model_pose = Eigen::Isometry3d::Identity();
    std::vector<SurfaceMap> model{WallModel(k)};
    model.push_back(DownsampleSurface(model[0]));
    model.push_back(DownsampleSurface(model[1]));

    // Truth: 1.5 cm towards the wall (plus in-plane motion the depth cannot see).
    const auto frame = Pyramid(WallDepth(k, 0.015, 0.002, 7), k);
    Eigen::Isometry3d predicted = Eigen::Isometry3d::Identity();
    predicted.translation() = Eigen::Vector3d(0.02, -0.01, 0.0);  // the constant-velocity guess
    predicted.linear() = Eigen::AngleAxisd(0.01, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    IcpConfig cfg;
    cfg.degeneracy_ratio = 0.002;
    IcpSummary summary;
    const Eigen::Isometry3d est =
        AlignPointToPlane(frame, model, k, model_pose, predicted, cfg, summary);
    ASSERT_TRUE(summary.success) << summary.BriefReport();
    EXPECT_EQ(summary.degenerate_directions, 3) << summary.BriefReport();
    EXPECT_LT(summary.min_eigen_ratio, 0.002);
    EXPECT_NEAR(est.translation().z(), 0.015, 0.002) << summary.BriefReport();
    EXPECT_NEAR(est.translation().x(), 0.02, 1e-3);
    EXPECT_NEAR(est.translation().y(), -0.01, 1e-3);
    const Eigen::AngleAxisd rel((predicted.linear().transpose() * est.linear()).eval());
    EXPECT_LT(rel.angle() * 180 / M_PI, 0.1);  // no spin about the normal, no tilt
}

// The guard leaves a well-constrained view alone: the analytic room is recovered as without it.
TEST(Icp, DegeneracyGuardKeepsAWellConstrainedView) {
    utto::testing::AnalyticRoom room;
    const Intrinsics k = utto::testing::KinectLike(320);
    TsdfConfig tc;
    tc.voxel_size = 0.01;
    TsdfVolume vol(tc);
    const Eigen::Isometry3d model_pose = utto::testing::OrbitPose(5, 11);
    const DepthImage model_depth = utto::testing::RenderDepth(room, k, model_pose);
    vol.Integrate(model_depth, k, model_pose);
    std::vector<SurfaceMap> model{RaycastSeeded(vol, k, model_pose, model_depth)};
    model.push_back(DownsampleSurface(model[0]));
    model.push_back(DownsampleSurface(model[1]));
    Vector6d xi;
    xi << 0.02, -0.03, 0.015, 0.04, -0.02, 0.03;
    const Eigen::Isometry3d truth = ExpTwist(xi) * model_pose;
    IcpConfig cfg;
    cfg.degeneracy_ratio = 0.002;
    IcpSummary summary;
    const Eigen::Isometry3d est =
        AlignPointToPlane(Pyramid(utto::testing::RenderDepth(room, k, truth), k), model, k,
                          model_pose, model_pose, cfg, summary);
    ASSERT_TRUE(summary.success) << summary.BriefReport();
    EXPECT_EQ(summary.degenerate_directions, 0);
    const Eigen::Isometry3d err = truth.inverse() * est;
    EXPECT_LT(err.translation().norm(), 0.002) << summary.BriefReport();
    EXPECT_LT(RotationAngle(err) * 180 / M_PI, 0.1);
}

// The guard's test uses the model's smooth normals where it has them. A lone wall whose model
// normals are tilted by +-6 degrees in stripes (as the vertex map's normals follow a sensor's
// disparity steps) looks constrained sideways; with the exact normals as the smooth ones the
// three free directions are held at the prediction and the constrained ones still converge.
TEST(Icp, SmoothNormalsRevealTheDegenerateDirections) {
    const Intrinsics k = utto::testing::KinectLike(160);
    const Eigen::Isometry3d model_pose = Eigen::Isometry3d::Identity();
    std::vector<SurfaceMap> model{WallModel(k)};
    const double tilt = 6.0 * M_PI / 180.0;
    model[0].smooth_normals.assign(model[0].normals.size(),
                                   Eigen::Vector3f(0, 0, -1));  // the wall's own
    for (size_t i = 0; i < model[0].normals.size(); ++i) {
        if (!model[0].Valid(i)) continue;
        const int u = static_cast<int>(i % static_cast<size_t>(k.width)),
                  v = static_cast<int>(i / static_cast<size_t>(k.width));
        const double ax = ((u / 4) % 2 == 0 ? 1 : -1) * tilt,
                     ay = ((v / 4) % 2 == 0 ? 1 : -1) * tilt;
        model[0].normals[i] = Eigen::Vector3f(static_cast<float>(std::sin(ax)),
                                              static_cast<float>(std::sin(ay)), -1.0f)
                                  .normalized();
    }
    model.push_back(DownsampleSurface(model[0]));
    model.push_back(DownsampleSurface(model[1]));
    ASSERT_EQ(model[2].smooth_normals.size(), model[2].normals.size());
    const auto frame = Pyramid(WallDepth(k, 0.015, 0.0, 7), k);
    Eigen::Isometry3d predicted = Eigen::Isometry3d::Identity();
    predicted.translation() = Eigen::Vector3d(0.02, -0.01, 0.0);
    IcpConfig cfg;
    cfg.degeneracy_ratio = 0.002;
    IcpSummary with, without;
    const Eigen::Isometry3d est =
        AlignPointToPlane(frame, model, k, model_pose, predicted, cfg, with);
    ASSERT_TRUE(with.success) << with.BriefReport();
    EXPECT_EQ(with.degenerate_directions, 3) << with.BriefReport();
    EXPECT_NEAR(est.translation().z(), 0.015, 0.002) << with.BriefReport();
    EXPECT_NEAR(est.translation().x(), 0.02, 1e-3);
    EXPECT_NEAR(est.translation().y(), -0.01, 1e-3);
    for (SurfaceMap& m : model) m.smooth_normals.clear();
    AlignPointToPlane(frame, model, k, model_pose, predicted, cfg, without);
    EXPECT_LT(without.degenerate_directions, 3) << without.BriefReport();
    EXPECT_GT(without.min_eigen_ratio, 10.0 * with.min_eigen_ratio)
        << with.BriefReport() << " / " << without.BriefReport();
}

// Point-to-plane ICP recovers a known transform between renderings of the analytic room.
#include <gtest/gtest.h>

#include "../common/synthetic_depth.hpp"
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
    const Eigen::Isometry3d est = AlignPointToPlane(frame, model, k, model_pose, model_pose, cfg, summary);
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

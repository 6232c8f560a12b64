#include <gtest/gtest.h>

#include <cmath>

#include "utto/core/error.hpp"
#include "utto/render/depth_renderer.hpp"
#include "utto/synth/mesh_builder.hpp"
#include "utto/synth/trajectory.hpp"

namespace {

using namespace utto::synth;

utto::render::PinholeIntrinsics SmallCamera() {
    return utto::render::PinholeIntrinsics{}.Resized(160, 120);
}

// A large square at world z = d facing the camera at the origin (identity pose looks along +z).
utto::core::Scene Plane(double d, int label) {
    MeshBuilder mb(100.0);
    mb.SetLabel(label, 4);
    mb.AddQuad({-50, -50, d}, {100, 0, 0}, {0, 100, 0}, {0, 0, -1});
    return mb.Build();
}

TEST(DepthRenderer, FrontoParallelPlaneRendersItsExactDistance) {
    for (double d : {0.5, 1.7, 3.25, 6.0}) {
        const utto::render::DepthRenderer r(Plane(d, 9));
        const utto::render::DepthFrame f = r.Render(Eigen::Isometry3d::Identity(), SmallCamera());
        ASSERT_EQ(f.depth.size(), 160U * 120U);
        for (size_t i = 0; i < f.depth.size(); ++i) {
            ASSERT_NEAR(f.depth[i], d, 2e-6 * d) << "pixel " << i;
            ASSERT_EQ(f.label[i], 9);
            ASSERT_EQ(f.instance[i], 4);
            const int u = static_cast<int>(i % 160), v = static_cast<int>(i / 160);
            const utto::render::PinholeIntrinsics k = SmallCamera();
            const double cos_expected =
                1.0 / Eigen::Vector3d((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0).norm();
            ASSERT_NEAR(f.cos_incidence[i], cos_expected, 1e-5);
        }
        // The central ray meets the plane head on.
        EXPECT_NEAR(f.cos_incidence[60 * 160 + 80], 1.0, 1e-4);
    }
}

// A posed camera in front of a tilted plane n.x = c: depth z(u, v) = c' / (n_c . K^-1 [u v 1]),
// with the plane expressed in the camera frame.
TEST(DepthRenderer, PosedCameraMatchesAnalyticDepthOfATiltedPlane) {
    MeshBuilder mb(100.0);
    const Eigen::Vector3d n = Eigen::Vector3d(0.3, -0.2, 1.0).normalized();
    const Eigen::Vector3d p0(1.0, 2.0, 0.5);
    const Eigen::Vector3d a = n.unitOrthogonal(), b = n.cross(a);
    mb.AddQuad(p0 - 40 * a - 40 * b, 80 * a, 80 * b, n);
    const utto::render::DepthRenderer r(mb.Build());
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() = LookRotation(0.7, -1.2, 0.1);
    pose.translation() = Eigen::Vector3d(1.2, 1.5, 2.5);
    const utto::render::PinholeIntrinsics k = SmallCamera();
    const utto::render::DepthFrame f = r.Render(pose, k);
    const Eigen::Matrix3d Rcw = pose.linear().transpose();
    const Eigen::Vector3d nc = Rcw * n;
    const double cc = n.dot(p0 - pose.translation());
    int checked = 0;
    for (int v = 0; v < k.height; ++v) {
        for (int u = 0; u < k.width; ++u) {
            const Eigen::Vector3d ray((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0);
            const double z = cc / nc.dot(ray);
            const float got = f.depth[static_cast<size_t>(v * k.width + u)];
            if (z <= 0 || z > 20.0) {
                EXPECT_EQ(got, 0.0F);
                continue;
            }
            ASSERT_NEAR(got, z, 1e-5 * z + 1e-6) << u << "," << v;
            const double cos_expected = std::abs(nc.dot(ray.normalized()));
            ASSERT_NEAR(f.cos_incidence[static_cast<size_t>(v * k.width + u)], cos_expected, 1e-4);
            ++checked;
        }
    }
    EXPECT_GT(checked, 160 * 120 / 2);
}

TEST(DepthRenderer, BoxCornerLabelsAndMisses) {
    MeshBuilder mb(1.0);
    mb.SetLabel(3, 11);
    mb.AddBox({-0.5, -0.5, 2.0}, {0.5, 0.5, 3.0});
    const utto::render::DepthRenderer r(mb.Build());
    const utto::render::PinholeIntrinsics k = SmallCamera();
    const utto::render::DepthFrame f = r.Render(Eigen::Isometry3d::Identity(), k);
    // Centre sees the front face at z = 2; a corner pixel misses.
    EXPECT_NEAR(f.depth[60 * 160 + 80], 2.0, 1e-6);
    EXPECT_EQ(f.label[60 * 160 + 80], 3);
    EXPECT_EQ(f.instance[60 * 160 + 80], 11);
    EXPECT_EQ(f.depth[0], 0.0F);
    EXPECT_EQ(f.label[0], 0);
    // Max depth turns far hits into misses.
    const utto::render::DepthFrame near = r.Render(Eigen::Isometry3d::Identity(), k, 1.5);
    EXPECT_EQ(near.depth[60 * 160 + 80], 0.0F);
    EXPECT_NEAR(r.CastRay({0, 0, 0}, {0, 0, 1}), 2.0, 1e-6);
    EXPECT_LT(r.CastRay({0, 0, 0}, {0, 0, -1}), 0.0);
}

// Rays through shared edges and vertices of a finely subdivided plane never slip through.
TEST(DepthRenderer, SubdividedSurfacesAreWatertight) {
    MeshBuilder mb(0.05);
    mb.AddQuad({-2, -2, 1.0}, {4, 0, 0}, {0, 4, 0}, {0, 0, -1});
    const utto::render::DepthRenderer r(mb.Build());
    utto::render::PinholeIntrinsics k;
    k.width = 161;
    k.height = 121;
    k.fx = k.fy = 80.0;  // one pixel per 1/80 m: many rays meet grid lines exactly
    k.cx = 80.0;
    k.cy = 60.0;
    const utto::render::DepthFrame f = r.Render(Eigen::Isometry3d::Identity(), k);
    for (size_t i = 0; i < f.depth.size(); ++i) ASSERT_NEAR(f.depth[i], 1.0, 1e-6) << "pixel " << i;
    // A wall seen head on by a camera built with LookRotation (rotation entries of 1e-17): the
    // central column runs along a shared vertical edge (this once came back empty).
    MeshBuilder wall(0.1);
    wall.AddRegion({1.0, -1.0, 0.0}, {0, 1, 0}, {0, 0, 1}, {0.0, 2.0}, {0.0, 3.0}, nullptr, {},
                   {-1, 0, 0});
    const utto::render::DepthRenderer rw(wall.Build());
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() = LookRotation(std::atan2(-1.2246467991473532e-16, 1.0), 0.0, 0.0);
    pose.translation() = Eigen::Vector3d(0.0, 0.0, 1.5);
    utto::render::PinholeIntrinsics kw;
    kw.width = kw.height = 9;
    kw.fx = kw.fy = 20.0;
    kw.cx = kw.cy = 4.0;
    const utto::render::DepthFrame fw = rw.Render(pose, kw);
    for (size_t i = 0; i < fw.depth.size(); ++i)
        ASSERT_NEAR(fw.depth[i], 1.0, 1e-5) << "pixel " << i;
}

TEST(DepthRenderer, RejectsEmptyMesh) {
    EXPECT_THROW(utto::render::DepthRenderer(utto::core::Scene{}), utto::core::Error);
}

TEST(PinholeIntrinsics, ResizedKeepsTheFieldOfView) {
    const utto::render::PinholeIntrinsics k;
    const utto::render::PinholeIntrinsics h = k.Resized(320, 240);
    EXPECT_DOUBLE_EQ(h.fx, 288.8);
    EXPECT_DOUBLE_EQ(h.cx, 159.5);
    EXPECT_DOUBLE_EQ(h.cy, 119.5);
    utto::render::PinholeIntrinsics bad;
    bad.fx = -1;
    EXPECT_THROW(bad.Validate(), utto::core::ConfigError);
}

}  // namespace

// TSDF fusion and ray casting against analytic surfaces (plane, sphere, the analytic room).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "../common/synthetic_depth.hpp"
#include "utto/core/error.hpp"
#include "utto/recon/raycast.hpp"
#include "utto/recon/tsdf_volume.hpp"

using namespace utto::recon;
using utto::testing::AnalyticRoom;

namespace {

/// Depth of the plane z = plane_z seen by a camera at the origin looking along +z.
DepthImage PlaneDepth(const Intrinsics& k, float plane_z) {
    DepthImage d;
    d.width = k.width;
    d.height = k.height;
    d.depth.assign(static_cast<size_t>(k.width) * k.height, plane_z);
    return d;
}

}  // namespace

TEST(TsdfVolume, FrontoParallelPlaneMatchesAnalyticSdf) {
    const Intrinsics k = utto::testing::KinectLike(160);
    TsdfConfig cfg;
    cfg.voxel_size = 0.02;
    TsdfVolume vol(cfg);
    const float plane = 1.0f;
    vol.Integrate(PlaneDepth(k, plane), k, Eigen::Isometry3d::Identity());
    const double tau = cfg.Truncation();
    int checked = 0;
    for (float z = 0.93f; z <= 1.03f; z += 0.01f) {
        float sdf = 0;
        ASSERT_TRUE(vol.SampleSdf(Eigen::Vector3f(0.05f, -0.03f, z), sdf)) << z;
        EXPECT_NEAR(sdf, std::clamp(plane - z, -static_cast<float>(tau), static_cast<float>(tau)),
                    1e-4)
            << z;
        ++checked;
    }
    EXPECT_GE(checked, 10);
    // Behind the band nothing is observed.
    float sdf = 0;
    EXPECT_FALSE(vol.SampleSdf(Eigen::Vector3f(0, 0, 1.3f), sdf));
}

TEST(TsdfVolume, SphereMatchesAnalyticSdfNearTheSurface) {
    // A sphere seen from several directions: near the surface the fused projective SDF is close to
    // the Euclidean distance (it equals it along the viewing rays).
    AnalyticRoom room;
    const Intrinsics k = utto::testing::KinectLike(320);
    TsdfConfig cfg;
    cfg.voxel_size = 0.01;
    TsdfVolume vol(cfg);
    for (int i = 0; i < 12; ++i)
        vol.Integrate(utto::testing::RenderDepth(room, k, utto::testing::OrbitPose(i, 12)), k,
                      utto::testing::OrbitPose(i, 12));
    // On the surface the fused SDF crosses zero; 5 mm outside it is positive and of that order
    // (the projective distance overestimates the Euclidean one at oblique views).
    double max_on = 0;
    int n = 0;
    for (int a = 0; a < 40; ++a) {
        const double th = 2 * M_PI * a / 40.0;
        const Eigen::Vector3d dir =
            Eigen::Vector3d(std::cos(th) * 0.6, -0.8, std::sin(th) * 0.6).normalized();
        const Eigen::Vector3d on = room.sphere_center + dir * room.sphere_radius;
        const Eigen::Vector3d out = room.sphere_center + dir * (room.sphere_radius + 0.005);
        float s_on = 0, s_out = 0;
        if (!vol.SampleSdf(on.cast<float>(), s_on) || !vol.SampleSdf(out.cast<float>(), s_out))
            continue;
        max_on = std::max(max_on, static_cast<double>(std::abs(s_on)));
        EXPECT_GT(s_out, 0.003f);
        EXPECT_LT(s_out, 0.02f);
        ++n;
    }
    EXPECT_GE(n, 30);
    EXPECT_LT(max_on, 0.0015);
}

TEST(Raycast, RecoversAnalyticDepth) {
    AnalyticRoom room;
    const Intrinsics k = utto::testing::KinectLike(320);
    TsdfConfig cfg;
    cfg.voxel_size = 0.01;
    TsdfVolume vol(cfg);
    const Eigen::Isometry3d pose = utto::testing::OrbitPose(3, 10);
    const DepthImage depth = utto::testing::RenderDepth(room, k, pose);
    for (int i = 0; i < 3; ++i) vol.Integrate(depth, k, pose);
    const SurfaceMap map = RaycastSeeded(vol, k, pose, depth);
    const Eigen::Isometry3d inv = pose.inverse();
    int valid = 0, good = 0;
    std::vector<double> errs;
    for (int v = 2; v < k.height - 2; ++v)
        for (int u = 2; u < k.width - 2; ++u) {
            const size_t i = static_cast<size_t>(v) * k.width + u;
            if (!map.Valid(i)) continue;
            ++valid;
            const double z = (inv * map.vertices[i].cast<double>()).z();
            if (std::abs(z - depth.depth[i]) < 0.003) ++good;
            errs.push_back(std::abs(z - depth.depth[i]));
        }
    std::sort(errs.begin(), errs.end());
    EXPECT_LT(errs[errs.size() / 2], 0.0005);      // median well under a millimetre
    EXPECT_LT(errs[errs.size() * 9 / 10], 0.002);  // the tail is at depth discontinuities
    EXPECT_GT(valid, k.width * k.height * 8 / 10);
    EXPECT_GT(good, valid * 90 / 100);
}

TEST(TsdfConfig, ValidateNamesTheField) {
    TsdfConfig cfg;
    cfg.voxel_size = -1;
    try {
        cfg.Validate();
        FAIL();
    } catch (const utto::core::ConfigError& e) {
        EXPECT_NE(std::string(e.what()).find("tsdf.voxel_size"), std::string::npos);
    }
}

// The ray cast's smooth normals (ICP's degeneracy test) come from the fused TSDF's gradient: on an
// oblique wall whose depth has a structured-light sensor's disparity steps (1/8 px, fixed in the
// image: about 1 cm at 2 m), fused from eight positions 1 cm apart sideways and 3 mm in depth (so
// that the steps fall at other places on the wall in each frame), they stay within a few degrees of
// the wall's normal, where normals from the latest frame's own vertex differences follow the steps.
TEST(Raycast, NormalsFollowTheFusedSurfaceNotTheDisparitySteps) {
    const Intrinsics k = utto::testing::KinectLike(320);
    const Eigen::Vector3d n = Eigen::Vector3d(-0.6, 0.0, -0.8).normalized();  // faces the camera
    const double plane_d =
        -2.0 * 0.8 / Eigen::Vector3d(-0.6, 0.0, -0.8).norm();  // n . X = d, through (0, 0, 2)
    const double fb = k.fx * 0.075;  // focal length x baseline, in pixel metres
    auto render = [&](const Eigen::Isometry3d& pose) {
        DepthImage d;
        d.width = k.width;
        d.height = k.height;
        d.depth.assign(static_cast<size_t>(k.width * k.height), 0.0f);
        const Eigen::Vector3d nc = pose.linear().transpose() * n;
        const double dc = plane_d - n.dot(pose.translation());
        for (int v = 0; v < k.height; ++v)
            for (int u = 0; u < k.width; ++u) {
                const Eigen::Vector3d ray((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0);
                const double z = dc / nc.dot(ray);
                if (!(z > 0.4 && z < 4.0)) continue;
                const double disparity = std::round(fb / z * 8.0) / 8.0;
                d.depth[static_cast<size_t>(v * k.width + u)] = static_cast<float>(fb / disparity);
            }
        return d;
    };
    TsdfConfig cfg;
    cfg.voxel_size = 0.01;
    TsdfVolume vol(cfg);
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    DepthImage last;
    for (int i = 0; i < 8; ++i) {
        pose.translation() = Eigen::Vector3d(0.01 * i, 0.0, 0.003 * i);
        last = render(pose);
        vol.Integrate(last, k, pose);
    }
    SurfaceMap latest = DepthToSurface(last, k);
    const Eigen::Isometry3f posef = pose.cast<float>();
    for (auto& p : latest.vertices) p = posef * p;
    ComputeNormals(latest, pose.translation().cast<float>());
    const SurfaceMap cast = RaycastSeeded(vol, k, pose, last);
    auto median_error_deg = [&](const SurfaceMap& m, const std::vector<Eigen::Vector3f>& normals) {
        std::vector<double> e;
        for (size_t i = 0; i < normals.size(); ++i)
            if (m.Valid(i) && !std::isnan(normals[i].x()))
                e.push_back(std::acos(std::min(1.0, std::abs(normals[i].cast<double>().dot(n)))) *
                            180.0 / M_PI);
        std::nth_element(e.begin(), e.begin() + static_cast<std::ptrdiff_t>(e.size() / 2), e.end());
        EXPECT_GT(e.size(), static_cast<size_t>(k.width * k.height / 2));
        return e[e.size() / 2];
    };
    ASSERT_EQ(cast.smooth_normals.size(), cast.normals.size());
    const double fused = median_error_deg(cast, cast.smooth_normals),
                 steps = median_error_deg(latest, latest.normals);
    EXPECT_LT(fused, 3.0);
    EXPECT_GT(steps, 2.0 * fused) << "vertex differences " << steps << " deg, TSDF gradient "
                                  << fused << " deg";
}

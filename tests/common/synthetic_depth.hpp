#pragma once
// An analytic indoor scene (a closed room with a sphere and a box in it) and exact depth
// renderings of it, for tests and benchmarks of tracking and fusion: the oracle geometry.

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "utto/recon/camera.hpp"

namespace utto::testing {

struct AnalyticRoom {
    Eigen::Vector3d room_min{-2.0, -2.0, 0.0}, room_max{2.0, 2.5, 2.6};
    Eigen::Vector3d sphere_center{0.4, 0.3, 0.8};
    double sphere_radius = 0.35;
    Eigen::Vector3d box_min{-0.9, -0.6, 0.0}, box_max{-0.3, 0.1, 0.7};
    Eigen::Vector3d box2_min{0.8, -1.2, 0.0}, box2_max{1.4, -0.8, 1.2};

    /// Distance along a unit ray to the first surface (inside the room), or +inf.
    [[nodiscard]] double Intersect(const Eigen::Vector3d& o, const Eigen::Vector3d& d) const {
        double best = std::numeric_limits<double>::infinity();
        for (int a = 0; a < 3; ++a) {  // room walls, seen from inside
            if (std::abs(d[a]) < 1e-12) continue;
            const double t = ((d[a] > 0 ? room_max[a] : room_min[a]) - o[a]) / d[a];
            if (t > 0) best = std::min(best, t);
        }
        const Eigen::Vector3d oc = o - sphere_center;
        const double b = oc.dot(d), c = oc.squaredNorm() - sphere_radius * sphere_radius,
                     disc = b * b - c;
        if (disc >= 0) {
            const double t = -b - std::sqrt(disc);
            if (t > 0) best = std::min(best, t);
        }
        for (const auto& [lo, hi] : {std::pair{box_min, box_max}, std::pair{box2_min, box2_max}}) {
            double t0 = 0, t1 = std::numeric_limits<double>::infinity();
            bool hit = true;
            for (int a = 0; a < 3 && hit; ++a) {
                if (std::abs(d[a]) < 1e-12) {
                    hit = o[a] >= lo[a] && o[a] <= hi[a];
                    continue;
                }
                double ta = (lo[a] - o[a]) / d[a], tb = (hi[a] - o[a]) / d[a];
                if (ta > tb) std::swap(ta, tb);
                t0 = std::max(t0, ta);
                t1 = std::min(t1, tb);
                hit = t0 <= t1;
            }
            if (hit && t0 > 0) best = std::min(best, t0);
        }
        return best;
    }

    /// Unsigned distance from p to the nearest surface of the scene.
    [[nodiscard]] double Distance(const Eigen::Vector3d& p) const {
        double d = std::abs(WallDistance(p));
        d = std::min(d, std::abs((p - sphere_center).norm() - sphere_radius));
        for (const auto& [lo, hi] : {std::pair{box_min, box_max}, std::pair{box2_min, box2_max}}) {
            const Eigen::Vector3d c = 0.5 * (lo + hi), e = 0.5 * (hi - lo);
            const Eigen::Vector3d q = (p - c).cwiseAbs() - e;
            const double outside = q.cwiseMax(0.0).norm(), inside = std::min(q.maxCoeff(), 0.0);
            d = std::min(d, std::abs(outside + inside));
        }
        return d;
    }

    /// Signed distance of the room walls only (positive inside), for TSDF checks away from objects.
    [[nodiscard]] double WallDistance(const Eigen::Vector3d& p) const {
        return std::min((p - room_min).minCoeff(), (room_max - p).minCoeff());
    }
};

/// Renders the z-depth image of `room` from camera-to-world `pose` (OpenCV convention).
inline recon::DepthImage RenderDepth(const AnalyticRoom& room, const recon::Intrinsics& k,
                                     const Eigen::Isometry3d& pose, double noise_sigma = 0.0,
                                     uint64_t seed = 0) {
    recon::DepthImage img;
    img.width = k.width;
    img.height = k.height;
    img.depth.assign(static_cast<size_t>(k.width) * k.height, 0.0f);
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> noise(0.0, 1.0);
    for (int v = 0; v < k.height; ++v) {
        for (int u = 0; u < k.width; ++u) {
            const Eigen::Vector3d ray_c((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0);
            const Eigen::Vector3d dir = pose.linear() * ray_c.normalized();
            const double t = room.Intersect(pose.translation(), dir);
            if (!std::isfinite(t)) continue;
            double z = t / ray_c.norm();
            if (noise_sigma > 0) z += noise_sigma * z * z * noise(rng);
            img.depth[static_cast<size_t>(v) * k.width + u] = static_cast<float>(z);
        }
    }
    return img;
}

/// A smooth camera path inside the room looking roughly towards its centre (frame i of n).
inline Eigen::Isometry3d OrbitPose(int i, int n) {
    const double s = static_cast<double>(i) / std::max(1, n - 1);
    const double ang = -0.4 + 1.2 * s;
    const Eigen::Vector3d eye(1.5 * std::sin(ang) + 0.2, -1.6 + 0.5 * s,
                              1.3 + 0.1 * std::sin(3 * s));
    const Eigen::Vector3d target(0.0, 0.2, 0.7);
    const Eigen::Vector3d z = (target - eye).normalized();
    const Eigen::Vector3d x = z.cross(Eigen::Vector3d(0, 0, 1)).normalized();  // right
    const Eigen::Vector3d y = z.cross(x);                                      // down
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear().col(0) = x;
    pose.linear().col(1) = y;
    pose.linear().col(2) = z;
    pose.translation() = eye;
    return pose;
}

/// Intrinsics in the style of a Kinect at the given width (4:3).
inline recon::Intrinsics KinectLike(int width) {
    const double s = width / 640.0;
    return {525.0 * s, 525.0 * s, 319.5 * s, 239.5 * s, width, width * 3 / 4};
}

}  // namespace utto::testing

#include "view_planner.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "utto/synth/camera.hpp"

namespace utto::synth::detail {

ViewScore ViewObservability(const DepthRenderer& renderer, const Eigen::Isometry3d& camera_to_world,
                            double max_depth, const Eigen::Vector3d& motion,
                            std::vector<Eigen::Vector3d>* world_points) {
    constexpr int kW = 48, kH = 36;
    const PinholeIntrinsics k = PinholeIntrinsics{}.Resized(kW, kH);
    const DepthFrame f = renderer.Render(camera_to_world, k, max_depth);
    auto point = [&](int u, int v) {
        const double z = f.depth[static_cast<size_t>(v * kW + u)];
        return Eigen::Vector3d((u - k.cx) / k.fx * z, (v - k.cy) / k.fy * z, z);
    };
    auto valid = [&](int u, int v) { return f.depth[static_cast<size_t>(v * kW + u)] > 0.0f; };
    if (world_points) {
        world_points->clear();
        for (int v = 0; v < kH; ++v)
            for (int u = 0; u < kW; ++u)
                if (valid(u, v)) world_points->push_back(camera_to_world * point(u, v));
    }
    using Matrix6d = Eigen::Matrix<double, 6, 6>;
    using Vector6d = Eigen::Matrix<double, 6, 1>;
    Matrix6d h = Matrix6d::Zero();
    for (int v = 1; v + 1 < kH; ++v) {
        for (int u = 1; u + 1 < kW; ++u) {
            if (!valid(u, v) || !valid(u - 1, v) || !valid(u + 1, v) || !valid(u, v - 1) || !valid(u, v + 1)) continue;
            const Eigen::Vector3d p = point(u, v);
            const Eigen::Vector3d du = point(u + 1, v) - point(u - 1, v), dv = point(u, v + 1) - point(u, v - 1);
            // Skip depth edges: the central differences would mix two surfaces.
            if (du.norm() > 0.2 * p.z() || dv.norm() > 0.2 * p.z()) continue;
            const Eigen::Vector3d n = du.cross(dv).normalized();
            if (!n.allFinite()) continue;
            const Eigen::Vector3d pn = p.cross(n);  // camera frame: the lever arm is p itself
            Vector6d j;
            j(0) = pn.x();
            j(1) = pn.y();
            j(2) = pn.z();
            j(3) = n.x();
            j(4) = n.y();
            j(5) = n.z();
            // Structured-light noise grows with z^2: far points constrain less (as in tracking).
            const double sc = std::max(1.0, (p.z() / 1.5) * (p.z() / 1.5));
            h += j * j.transpose() / (sc * sc);
        }
    }
    const double tt = h.bottomRightCorner<3, 3>().trace(), tr = h.topLeftCorner<3, 3>().trace();
    if (!(tt > 0) || !(tr > 0)) return {};
    Vector6d d;
    d.head<3>().setConstant(std::sqrt(tt / tr));
    d.tail<3>().setOnes();
    const Eigen::SelfAdjointEigenSolver<Matrix6d> es(d.asDiagonal() * h * d.asDiagonal());
    const double rays = static_cast<double>((kW - 2) * (kH - 2));
    ViewScore s;
    s.all = std::max(0.0, es.eigenvalues()(0)) / rays;
    // Information on a translation along `motion` with the other five directions free:
    // 1 / (e^T H^-1 e), e = (0, 0, 0, motion); translations are not rescaled by d.
    const double mn = motion.norm();
    if (!(mn > 0)) {
        s.motion = s.all;
        return s;
    }
    Vector6d e = Vector6d::Zero();
    e.tail<3>() = motion / mn;
    const double top = es.eigenvalues()(5);
    double var = 0.0;
    for (int i = 0; i < 6; ++i) {
        const double c = es.eigenvectors().col(i).dot(e);
        if (es.eigenvalues()(i) <= 1e-12 * top) {
            if (c * c > 1e-12) return ViewScore{s.all, 0.0};
            continue;
        }
        var += c * c / es.eigenvalues()(i);
    }
    s.motion = var > 0 ? 1.0 / (var * rays) : s.all;
    return s;
}

}  // namespace utto::synth::detail

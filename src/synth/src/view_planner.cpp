#include "view_planner.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <optional>
#include <unordered_set>

#include "utto/core/point_to_plane_information.hpp"
#include "utto/render/camera.hpp"

namespace utto::synth::detail {

ViewScore ViewObservability(const render::DepthRenderer& renderer,
                            const Eigen::Isometry3d& camera_to_world, double max_depth,
                            const Eigen::Vector3d& motion,
                            std::vector<Eigen::Vector3d>* world_points) {
    constexpr int kW = 48, kH = 36;
    const render::PinholeIntrinsics k = render::PinholeIntrinsics{}.Resized(kW, kH);
    const render::DepthFrame f = renderer.Render(camera_to_world, k, max_depth);
    auto point = [&](int u, int v) {
        const double z = f.depth[static_cast<size_t>(v * kW + u)];
        return Eigen::Vector3d((u - k.cx) / k.fx * z, (v - k.cy) / k.fy * z, z);
    };
    // The sensor returns nothing closer than 0.4 m (as SensorNoise's default minimum range).
    auto valid = [&](int u, int v) { return f.depth[static_cast<size_t>(v * kW + u)] >= 0.4f; };
    int near = 0;
    for (const float z : f.depth) near += z > 0.0f && z < kNearDepth ? 1 : 0;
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
            if (!valid(u, v) || !valid(u - 1, v) || !valid(u + 1, v) || !valid(u, v - 1) ||
                !valid(u, v + 1))
                continue;
            const Eigen::Vector3d p = point(u, v);
            const Eigen::Vector3d du = point(u + 1, v) - point(u - 1, v),
                                  dv = point(u, v + 1) - point(u, v - 1);
            // Skip depth edges: the central differences would mix two surfaces.
            if (du.norm() > 0.2 * p.z() || dv.norm() > 0.2 * p.z()) continue;
            const Eigen::Vector3d n = du.cross(dv).normalized();
            if (!n.allFinite()) continue;
            const Vector6d j =
                core::PointToPlaneJacobian(p, n);  // camera frame: the lever arm is p itself
            // Structured-light noise grows with z^2: far points constrain less (as in tracking).
            const double sc = std::max(1.0, (p.z() / 1.5) * (p.z() / 1.5));
            h += j * j.transpose() / (sc * sc);
        }
    }
    const std::optional<core::LeverArmScaledInformation> scaled = core::ScaleByLeverArm(h);
    if (!scaled) return {};
    const Eigen::SelfAdjointEigenSolver<Matrix6d>& es = scaled->eigen;
    const double rays = static_cast<double>((kW - 2) * (kH - 2));
    ViewScore s;
    s.near = static_cast<double>(near) / static_cast<double>(kW * kH);
    s.all = std::max(0.0, es.eigenvalues()(0)) / rays;
    // Information on a translation along `motion` with the other five directions free:
    // 1 / (e^T H^-1 e), e = (0, 0, 0, motion); the lever-arm scale leaves translations as they are.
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
            if (c * c > 1e-12) return ViewScore{s.all, 0.0, s.near};
            continue;
        }
        var += c * c / es.eigenvalues()(i);
    }
    s.motion = var > 0 ? 1.0 / (var * rays) : s.all;
    return s;
}

namespace {
constexpr double kCoverWeight = 3.0;  ///< weight of new coverage against one knot of observability
constexpr double kObsSlack =
    0.25;  ///< coverage may cost at most this much observability to go per choice
constexpr double kStepPenalty = 0.02;  ///< per yaw or pitch step between consecutive knots
constexpr double kLowObs = 1.0;        ///< a knot below this saturated observability is a weak view
constexpr double kLowPenalty = 4.0;    ///< extra cost per unit below kLowObs: avoid weak stretches
}  // namespace

std::vector<size_t> PlanKnots(const std::vector<double>& obs,
                              const std::vector<std::vector<int64_t>>& cells, size_t knots,
                              int n_yaw, int n_pitch, bool yaw_wraps, int max_yaw_steps,
                              double knot_weight, size_t still_knots) {
    const auto nc = static_cast<size_t>(n_yaw * n_pitch);
    // Whether candidate j at knot k can follow candidate i at knot k - 1, and the cost of the
    // turn; the first still_knots keep their view.
    auto reachable = [&](size_t k, size_t i, size_t j, double* penalty) {
        int dy = std::abs(static_cast<int>(i) / n_pitch - static_cast<int>(j) / n_pitch);
        if (yaw_wraps) dy = std::min(dy, n_yaw - dy);
        const int dp = std::abs(static_cast<int>(i) % n_pitch - static_cast<int>(j) % n_pitch);
        *penalty = kStepPenalty * (dy + dp);
        return dy <= max_yaw_steps && dp <= 1 && (k >= still_knots || i == j);
    };
    std::vector<double> togo(knots * nc, 0.0);
    for (size_t k = knots; k-- > 0;) {
        for (size_t j = 0; j < nc; ++j) {
            double future = 0.0;
            if (k + 1 < knots) {
                future = -1e300;
                for (size_t i = 0; i < nc; ++i) {
                    double pen = 0.0;
                    if (reachable(k + 1, j, i, &pen))
                        future = std::max(future, togo[(k + 1) * nc + i] - pen);
                }
            }
            // A weak view costs more than its shortfall: one stretch of them is where tracking
            // slides.
            const double o = obs[k * nc + j];
            togo[k * nc + j] =
                knot_weight * (o - kLowPenalty * std::max(0.0, kLowObs - o)) + future;
        }
    }
    std::vector<size_t> picks(knots);
    std::unordered_set<int64_t> seen;
    std::vector<char> allowed(nc);
    std::vector<double> pen(nc);
    std::vector<size_t> gain(nc);
    size_t j = nc / 2;
    for (size_t k = 0; k < knots; ++k) {
        size_t best_gain = 1;
        double best_togo = -1e300;
        for (size_t i = 0; i < nc; ++i) {
            pen[i] = 0.0;
            allowed[i] = k == 0 || reachable(k, j, i, &pen[i]) ? 1 : 0;
            gain[i] = 0;
            if (!allowed[i]) continue;
            for (int64_t c : cells[k * nc + i]) gain[i] += seen.count(c) == 0 ? 1 : 0;
            best_gain = std::max(best_gain, gain[i]);
            best_togo = std::max(best_togo, togo[k * nc + i] - pen[i]);
        }
        // Coverage only chooses among views whose observability to go (this knot and the best
        // continuation) is nearly that of the best reachable one: a greedy choice on this knot's
        // observability alone can walk into a corner from which no good view is reachable.
        size_t pick = j;
        double best = -1e300;
        for (size_t i = 0; i < nc; ++i) {
            if (!allowed[i] || togo[k * nc + i] - pen[i] < best_togo - knot_weight * kObsSlack)
                continue;
            // The first view matters most: it must constrain the start on its own.
            const double v =
                togo[k * nc + i] - pen[i] + (k == 0 ? 4.0 * obs[i] : 0.0) +
                kCoverWeight * static_cast<double>(gain[i]) / static_cast<double>(best_gain);
            if (v > best) {
                best = v;
                pick = i;
            }
        }
        j = pick;
        seen.insert(cells[k * nc + j].begin(), cells[k * nc + j].end());
        picks[k] = j;
    }
    return picks;
}

}  // namespace utto::synth::detail

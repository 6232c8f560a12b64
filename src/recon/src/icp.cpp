#include "utto/recon/icp.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include <Eigen/Eigenvalues>
#include <array>
#include <cmath>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "utto/core/error.hpp"
#include "utto/core/point_to_plane_information.hpp"
#include "utto/recon/se3.hpp"

namespace utto::recon {
namespace {

/// The upper triangle of J^T W J (21 values), J^T W r (6), sum r^2, the count and the upper
/// triangle of the degeneracy test's J_s^T W J_s (21; J_s uses the model's smooth normals), flat
/// so the per-pixel update is a run of fused multiply-adds the compiler can vectorise.
struct NormalEquations {
    std::array<double, 50> v{};

    void Add(const NormalEquations& o) {
        for (size_t i = 0; i < v.size(); ++i) v[i] += o.v[i];
    }
    void Accumulate(const float j[6], float r, float w) {
        size_t k = 0;
        for (int a = 0; a < 6; ++a) {
            const double wa = static_cast<double>(w * j[a]);
            for (int b = a; b < 6; ++b) v[k++] += wa * static_cast<double>(j[b]);
        }
        for (int a = 0; a < 6; ++a)
            v[21 + static_cast<size_t>(a)] += static_cast<double>(w * j[a] * r);
        v[27] += static_cast<double>(r * r);
        v[28] += 1.0;
    }
    void AccumulateDetection(const float j[6], float w) {
        size_t k = 29;
        for (int a = 0; a < 6; ++a) {
            const double wa = static_cast<double>(w * j[a]);
            for (int b = a; b < 6; ++b) v[k++] += wa * static_cast<double>(j[b]);
        }
    }
    [[nodiscard]] int64_t Count() const { return static_cast<int64_t>(v[28]); }
    [[nodiscard]] Matrix6d Detection() const {
        Matrix6d h;
        size_t k = 29;
        for (int a = 0; a < 6; ++a)
            for (int c = a; c < 6; ++c) h(a, c) = h(c, a) = v[k++];
        return h;
    }
    [[nodiscard]] double SumSquares() const { return v[27]; }
    void Unpack(Matrix6d& h, Vector6d& b) const {
        size_t k = 0;
        for (int a = 0; a < 6; ++a)
            for (int c = a; c < 6; ++c) h(a, c) = h(c, a) = v[k++];
        for (int a = 0; a < 6; ++a) b(a) = v[21 + static_cast<size_t>(a)];
    }
};

struct LevelGeometry {
    Eigen::Matrix3f r_cur;        ///< current camera-to-world rotation
    Eigen::Vector3f t_cur;        ///< also the centre of the rotation parameters
    Eigen::Matrix3f r_model_inv;  ///< world-to-model-camera
    Eigen::Vector3f t_model_inv;
    float fx, fy, cx, cy;
    float max_dist2, cos_angle, huber;
    float inv_depth_ref;  ///< 1 / depth_weight_reference, 0 = no depth weights
    bool detect;  ///< accumulate the degeneracy test's system (guard on, model has smooth normals)
};

NormalEquations Reduce(const SurfaceMap& frame, const SurfaceMap& model, const LevelGeometry& g) {
    const int w = frame.width, h = frame.height;
    return tbb::parallel_deterministic_reduce(
        tbb::blocked_range<int>(0, h, 8), NormalEquations{},
        [&](const tbb::blocked_range<int>& rows, NormalEquations acc) {
            for (int y = rows.begin(); y != rows.end(); ++y) {
                for (int x = 0; x < w; ++x) {
                    const size_t i = static_cast<size_t>(y) * w + x;
                    if (!frame.Valid(i)) continue;
                    const Eigen::Vector3f p = g.r_cur * frame.vertices[i] + g.t_cur;
                    const Eigen::Vector3f q = g.r_model_inv * p + g.t_model_inv;
                    if (q.z() <= 0) continue;
                    const float uf = g.fx * q.x() / q.z() + g.cx + 0.5f,
                                vf = g.fy * q.y() / q.z() + g.cy + 0.5f;
                    // Compare as floats first: a huge or NaN projection must not reach the cast.
                    if (!(uf >= 0) || !(vf >= 0) || !(uf < static_cast<float>(w)) ||
                        !(vf < static_cast<float>(h)))
                        continue;
                    const int u = static_cast<int>(uf), v = static_cast<int>(vf);
                    const size_t j = static_cast<size_t>(v) * w + u;
                    if (!model.Valid(j)) continue;
                    const Eigen::Vector3f& mv = model.vertices[j];
                    const Eigen::Vector3f& mn = model.normals[j];
                    const Eigen::Vector3f diff = p - mv;
                    if (diff.squaredNorm() > g.max_dist2) continue;
                    if ((g.r_cur * frame.normals[i]).dot(mn) < g.cos_angle) continue;
                    const float r = mn.dot(diff);
                    // Noise ~ z^2: the residual in units of the noise at the reference depth.
                    const float zr = frame.vertices[i].z() * g.inv_depth_ref;
                    const float sc = zr > 1.0f ? zr * zr : 1.0f;
                    const float ar = std::abs(r) / sc;
                    const float wgt = (ar <= g.huber ? 1.0f : g.huber / ar) / (sc * sc);
                    const Eigen::Vector3f lever = p - g.t_cur;
                    acc.Accumulate(core::PointToPlaneJacobian(lever, mn).data(), r, wgt);
                    if (g.detect)
                        acc.AccumulateDetection(
                            core::PointToPlaneJacobian(lever, model.smooth_normals[j]).data(), wgt);
                }
            }
            return acc;
        },
        [](NormalEquations a, const NormalEquations& b) {
            a.Add(b);
            return a;
        });
}

/// Solves h xi = -b. With `ratio` > 0, in coordinates where rotations are lengths at the mean
/// lever arm, the eigen-directions of the detection matrix `hd` with eigenvalue < ratio * largest
/// get no update (they keep the current estimate, i.e. the prediction), as in Zhang, Kaess, Singh
/// (ICRA 2016); h is solved in the remaining subspace. `hd` is h built with the model's smooth
/// normals: the vertex map's normals carry the sensor's disparity steps, which make a wall-and-
/// floor slide look constrained (and pull it back onto the model's steps).
Vector6d SolveGuarded(const Matrix6d& h, const Vector6d& b, const Matrix6d& hd, double ratio,
                      int& held, double& min_ratio) {
    held = 0;
    min_ratio = 0;
    if (ratio <= 0) return h.ldlt().solve(-b);
    const std::optional<core::LeverArmScaledInformation> scaled = core::ScaleByLeverArm(hd);
    if (!scaled) return h.ldlt().solve(-b);
    const Vector6d& d = scaled->scale;
    const Eigen::SelfAdjointEigenSolver<Matrix6d>& es = scaled->eigen;
    const Vector6d lambda = es.eigenvalues();  // ascending
    const double top = lambda(5);
    if (!(top > 0)) return Vector6d::Zero();
    min_ratio = lambda(0) / top;
    // Eigenvalues ascend: the first `held` directions are the ones under the threshold.
    while (held < 6 && lambda(held) < ratio * top) ++held;
    if (held == 0) return h.ldlt().solve(-b);
    if (held == 6) return Vector6d::Zero();
    const Eigen::Matrix<double, 6, Eigen::Dynamic> keep = es.eigenvectors().rightCols(6 - held);
    // In the scaled coordinates xi_n = D^-1 xi: minimise over xi_n = keep * y.
    const Matrix6d hn = d.asDiagonal() * h * d.asDiagonal();
    const Vector6d bn = d.asDiagonal() * b;
    const Eigen::MatrixXd hk = keep.transpose() * hn * keep;
    const Eigen::VectorXd y = hk.ldlt().solve(-(keep.transpose() * bn));
    return d.asDiagonal() * (keep * y);
}

}  // namespace

void IcpConfig::Validate() const {
    if (iterations.empty()) throw core::ConfigError("icp.iterations: must name at least one level");
    for (int it : iterations)
        if (it < 0)
            throw core::ConfigError("icp.iterations = " + std::to_string(it) + ": must be >= 0");
    if (!(min_distance > 0) || max_distance < min_distance)
        throw core::ConfigError(
            "icp.min_distance/max_distance: need 0 < min_distance <= max_distance");
    if (!(max_normal_angle_deg > 0 && max_normal_angle_deg <= 180))
        throw core::ConfigError("icp.max_normal_angle_deg = " +
                                std::to_string(max_normal_angle_deg) + ": must be in (0, 180]");
    if (!(degeneracy_ratio >= 0 && degeneracy_ratio < 1))
        throw core::ConfigError("icp.degeneracy_ratio = " + std::to_string(degeneracy_ratio) +
                                ": must be in [0, 1)");
    if (!(huber_delta > 0)) throw core::ConfigError("icp.huber_delta: must be > 0");
    if (!(depth_weight_reference >= 0))
        throw core::ConfigError("icp.depth_weight_reference: must be >= 0");
    if (!(max_step_translation > 0))
        throw core::ConfigError("icp.max_step_translation: must be > 0");
    if (!(max_step_rotation_deg > 0))
        throw core::ConfigError("icp.max_step_rotation_deg: must be > 0");
    if (min_inlier_fraction < 0 || min_inlier_fraction > 1)
        throw core::ConfigError("icp.min_inlier_fraction: must be in [0, 1]");
}

nlohmann::json IcpConfig::ToJson() const {
    return {{"iterations", iterations},
            {"max_distance", max_distance},
            {"min_distance", min_distance},
            {"max_normal_angle_deg", max_normal_angle_deg},
            {"huber_delta", huber_delta},
            {"min_inlier_fraction", min_inlier_fraction},
            {"degeneracy_ratio", degeneracy_ratio},
            {"depth_weight_reference", depth_weight_reference},
            {"max_step_translation", max_step_translation},
            {"max_step_rotation_deg", max_step_rotation_deg},
            {"convergence_step", convergence_step}};
}

std::string IcpSummary::BriefReport() const {
    std::ostringstream s;
    s << (success ? "ok" : "failed") << ", " << iterations << " iterations, " << inliers << "/"
      << valid_pixels << " inliers, rmse " << rmse * 1000.0 << " mm";
    if (degenerate_directions > 0)
        s << ", " << degenerate_directions << " degenerate directions held";
    if (!message.empty()) s << " (" << message << ")";
    return s.str();
}

Eigen::Isometry3d AlignPointToPlane(const std::vector<SurfaceMap>& frame,
                                    const std::vector<SurfaceMap>& model, const Intrinsics& k,
                                    const Eigen::Isometry3d& model_pose,
                                    const Eigen::Isometry3d& initial, const IcpConfig& config,
                                    IcpSummary& summary) {
    summary = IcpSummary{};
    const int levels =
        static_cast<int>(std::min({frame.size(), model.size(), config.iterations.size()}));
    Eigen::Isometry3d pose = initial;
    const Eigen::Isometry3d model_inv = model_pose.inverse();
    NormalEquations last;
    for (int level = levels - 1; level >= 0; --level) {
        const Intrinsics kl = k.Downsampled(level);
        const double frac = levels > 1 ? static_cast<double>(level) / (levels - 1) : 0.0;
        const double gate =
            config.min_distance + frac * (config.max_distance - config.min_distance);
        LevelGeometry g{};
        g.r_model_inv = model_inv.linear().cast<float>();
        g.t_model_inv = model_inv.translation().cast<float>();
        g.fx = static_cast<float>(kl.fx);
        g.fy = static_cast<float>(kl.fy);
        g.cx = static_cast<float>(kl.cx);
        g.cy = static_cast<float>(kl.cy);
        g.max_dist2 = static_cast<float>(gate * gate);
        g.cos_angle = static_cast<float>(std::cos(config.max_normal_angle_deg * M_PI / 180.0));
        g.huber = static_cast<float>(config.huber_delta);
        g.inv_depth_ref = config.depth_weight_reference > 0
                              ? static_cast<float>(1.0 / config.depth_weight_reference)
                              : 0.0f;
        const SurfaceMap& model_level = model[static_cast<size_t>(level)];
        const bool has_smooth = model_level.smooth_normals.size() == model_level.normals.size();
        g.detect = config.degeneracy_ratio > 0 && has_smooth;
        for (int it = 0; it < config.iterations[static_cast<size_t>(level)]; ++it) {
            g.r_cur = pose.linear().cast<float>();
            g.t_cur = pose.translation().cast<float>();
            NormalEquations eq =
                Reduce(frame[static_cast<size_t>(level)], model[static_cast<size_t>(level)], g);
            ++summary.iterations;
            last = eq;
            if (eq.Count() < 6) break;
            Matrix6d hs;
            Vector6d b;
            eq.Unpack(hs, b);
            // Without smooth normals the test runs on the data's own system.
            const Matrix6d hd = g.detect ? eq.Detection() : hs;
            const Vector6d xi =
                SolveGuarded(hs, b, hd, config.degeneracy_ratio, summary.degenerate_directions,
                             summary.min_eigen_ratio);
            if (!xi.allFinite()) break;
            // The rotation acts about the camera centre (the Jacobian's lever arms are p - t).
            const Eigen::Isometry3d step = ExpTwist(xi);
            pose.linear() = step.linear() * pose.linear();
            pose.translation() += step.translation();
            pose = Orthonormalised(pose);
            if (xi.norm() < config.convergence_step) break;
        }
    }
    int64_t valid = 0;
    for (size_t i = 0; i < frame[0].vertices.size(); ++i) valid += frame[0].Valid(i) ? 1 : 0;
    summary.valid_pixels = valid;
    summary.inliers = last.Count();
    summary.rmse =
        last.Count() > 0 ? std::sqrt(last.SumSquares() / static_cast<double>(last.Count())) : 0.0;
    const bool enough = valid > 0 && static_cast<double>(last.Count()) >=
                                         config.min_inlier_fraction * static_cast<double>(valid);
    const Eigen::Isometry3d delta = initial.inverse() * pose, step = model_pose.inverse() * pose;
    const bool plausible = delta.translation().norm() < 0.3 && RotationAngle(delta) < 0.5 &&
                           step.translation().norm() <= config.max_step_translation &&
                           RotationAngle(step) <= config.max_step_rotation_deg * M_PI / 180.0;
    summary.success = enough && plausible;
    if (!enough)
        summary.message = "too few correspondences";
    else if (!plausible)
        summary.message = "implausibly large motion";
    return summary.success ? pose : initial;
}

}  // namespace utto::recon

#include "utto/recon/trajectory_metrics.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

#include "utto/core/error.hpp"
#include "utto/recon/se3.hpp"

namespace utto::recon {
namespace {

Eigen::Isometry3d Rigid(const Alignment& a) {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = a.rotation;
    t.translation() = a.translation;
    return t;
}

// Umeyama on each pose's centre and the tips of its axes at 1 m (pairs listed in `idx`).
Eigen::Isometry3d PoseAlignment(const std::vector<Eigen::Isometry3d>& estimate,
                                const std::vector<Eigen::Isometry3d>& reference,
                                const std::vector<size_t>& idx) {
    const auto n = static_cast<Eigen::Index>(4 * idx.size());
    Eigen::Matrix3Xd ps(3, n), pd(3, n);
    for (size_t j = 0; j < idx.size(); ++j) {
        const auto c = static_cast<Eigen::Index>(4 * j);
        const Eigen::Isometry3d& est = estimate[idx[j]];
        const Eigen::Isometry3d& ref = reference[idx[j]];
        ps.col(c) = est.translation();
        pd.col(c) = ref.translation();
        for (int axis = 0; axis < 3; ++axis) {
            ps.col(c + 1 + axis) = est.translation() + est.linear().col(axis);
            pd.col(c + 1 + axis) = ref.translation() + ref.linear().col(axis);
        }
    }
    return Rigid(UmeyamaAlignment(ps, pd, false));
}

}  // namespace

Alignment UmeyamaAlignment(const Eigen::Matrix3Xd& source, const Eigen::Matrix3Xd& target,
                           bool with_scale) {
    if (source.cols() != target.cols() || source.cols() < 3)
        throw core::Error("UmeyamaAlignment: need >= 3 corresponding points, got " +
                          std::to_string(source.cols()) + "/" + std::to_string(target.cols()));
    const auto n = static_cast<double>(source.cols());
    const Eigen::Vector3d mu_s = source.rowwise().mean(), mu_t = target.rowwise().mean();
    const Eigen::Matrix3Xd xs = source.colwise() - mu_s, xt = target.colwise() - mu_t;
    const Eigen::Matrix3d cov = xt * xs.transpose() / n;
    Eigen::JacobiSVD<Eigen::Matrix3d> svd(cov, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Matrix3d s = Eigen::Matrix3d::Identity();
    if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0) s(2, 2) = -1;
    Alignment a;
    a.rotation = svd.matrixU() * s * svd.matrixV().transpose();
    if (with_scale) {
        const double var_s = xs.squaredNorm() / n;
        a.scale = var_s > 0 ? (svd.singularValues().asDiagonal() * s).trace() / var_s : 1.0;
    }
    a.translation = mu_t - a.scale * a.rotation * mu_s;
    return a;
}

TrajectoryErrors EvaluateTrajectory(const std::vector<Eigen::Isometry3d>& estimate,
                                    const std::vector<Eigen::Isometry3d>& reference,
                                    const std::vector<bool>& valid) {
    TrajectoryErrors e;
    std::vector<size_t> idx;
    for (size_t i = 0; i < estimate.size() && i < reference.size() && i < valid.size(); ++i)
        if (valid[i]) idx.push_back(i);
    e.pairs = static_cast<int64_t>(idx.size());
    if (idx.size() < 3) return e;
    Eigen::Matrix3Xd src(3, static_cast<Eigen::Index>(idx.size())),
        dst(3, static_cast<Eigen::Index>(idx.size()));
    for (size_t j = 0; j < idx.size(); ++j) {
        src.col(static_cast<Eigen::Index>(j)) = estimate[idx[j]].translation();
        dst.col(static_cast<Eigen::Index>(j)) = reference[idx[j]].translation();
    }
    const Alignment a = UmeyamaAlignment(src, dst, false);
    e.alignment = Rigid(a);
    const Eigen::Matrix3Xd centred = dst.colwise() - dst.rowwise().mean();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> spread(centred * centred.transpose() /
                                                                static_cast<double>(dst.cols()));
    e.position_spread = std::sqrt(std::max(0.0, spread.eigenvalues()(1)));
    e.pose_alignment = PoseAlignment(estimate, reference, idx);
    e.mesh_alignment_by_poses = e.position_spread < kMinAlignmentSpread;
    e.mesh_alignment = e.mesh_alignment_by_poses ? e.pose_alignment : e.alignment;
    double sum2 = 0, sum = 0;
    for (Eigen::Index j = 0; j < src.cols(); ++j) {
        const double d = (a.rotation * src.col(j) + a.translation - dst.col(j)).norm();
        sum2 += d * d;
        sum += d;
        e.ate_max = std::max(e.ate_max, d);
    }
    e.ate_rmse = std::sqrt(sum2 / static_cast<double>(src.cols()));
    e.ate_mean = sum / static_cast<double>(src.cols());
    double t2 = 0, r2 = 0;
    int64_t m = 0;
    for (size_t j = 1; j < idx.size(); ++j) {
        const Eigen::Isometry3d de = estimate[idx[j - 1]].inverse() * estimate[idx[j]];
        const Eigen::Isometry3d dr = reference[idx[j - 1]].inverse() * reference[idx[j]];
        const Eigen::Isometry3d err = dr.inverse() * de;
        t2 += err.translation().squaredNorm();
        const double ang = RotationAngle(err) * 180.0 / M_PI;
        r2 += ang * ang;
        ++m;
    }
    e.rpe_trans_rmse = std::sqrt(t2 / static_cast<double>(m));
    e.rpe_rot_rmse_deg = std::sqrt(r2 / static_cast<double>(m));
    return e;
}

}  // namespace utto::recon

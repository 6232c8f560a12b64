#include "utto/recon/se3.hpp"

#include <algorithm>
#include <cmath>

namespace utto::recon {

Eigen::Isometry3d ExpTwist(const Vector6d& xi) {
    const Eigen::Vector3d w = xi.head<3>();
    const double angle = w.norm();
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    if (angle > 1e-12) t.linear() = Eigen::AngleAxisd(angle, w / angle).toRotationMatrix();
    t.translation() = xi.tail<3>();
    return t;
}

Eigen::Isometry3d Orthonormalised(const Eigen::Isometry3d& pose) {
    Eigen::Isometry3d out = pose;
    out.linear() = Eigen::Quaterniond(pose.rotation()).normalized().toRotationMatrix();
    return out;
}

Eigen::Isometry3d PredictConstantVelocity(const Eigen::Isometry3d& before,
                                          const Eigen::Isometry3d& last) {
    Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
    out.linear() = (last.linear() * before.linear().transpose()) * last.linear();
    out.translation() = 2.0 * last.translation() - before.translation();
    return Orthonormalised(out);
}

Eigen::Isometry3d LimitVelocityChange(const Eigen::Isometry3d& before,
                                      const Eigen::Isometry3d& last, const Eigen::Isometry3d& pose,
                                      double max_translation, double max_rotation, bool* limited) {
    const Eigen::Matrix3d r_old = last.linear() * before.linear().transpose();
    const Eigen::Vector3d t_old = last.translation() - before.translation();
    Eigen::Vector3d dt = (pose.translation() - last.translation()) - t_old;
    Eigen::AngleAxisd dr(
        Eigen::Matrix3d(pose.linear() * last.linear().transpose() * r_old.transpose()));
    const bool fast = max_translation > 0 && dt.norm() > max_translation;
    const bool turning = max_rotation > 0 && dr.angle() > max_rotation;
    if (limited) *limited = fast || turning;
    if (!fast && !turning) return last;
    if (fast) dt *= max_translation / dt.norm();
    if (turning) dr.angle() = max_rotation;
    const Eigen::Matrix3d r_new = dr.toRotationMatrix() * r_old;
    Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
    base.linear() = r_new.transpose() * pose.linear();
    base.translation() = pose.translation() - (t_old + dt);
    return base;
}

Eigen::Isometry3d Interpolate(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double s) {
    Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
    out.linear() = Eigen::Quaterniond(a.rotation())
                       .slerp(s, Eigen::Quaterniond(b.rotation()))
                       .normalized()
                       .toRotationMatrix();
    out.translation() = (1.0 - s) * a.translation() + s * b.translation();
    return out;
}

double RotationAngle(const Eigen::Isometry3d& pose) {
    const double c = std::clamp((pose.linear().trace() - 1.0) * 0.5, -1.0, 1.0);
    return std::acos(c);
}

}  // namespace utto::recon

#pragma once
// Small SE(3) helpers: the exponential used by ICP updates and pose interpolation for priors.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace utto::recon {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

/// exp of a twist (omega, v): rotation by Rodrigues' formula, translation v (the first-order
/// left-multiplicative update p' = p + omega x p + v used by point-to-plane ICP).
Eigen::Isometry3d ExpTwist(const Vector6d& xi);

/// Re-orthonormalises the rotation part (guards against drift from repeated products).
Eigen::Isometry3d Orthonormalised(const Eigen::Isometry3d& pose);

/// The constant-velocity prediction of the pose after `last`, with the translation's velocity in
/// the world frame (t_last + (t_last - t_before)) and the rotation's repeated (R_last R_before^T
/// R_last), re-orthonormalised. A hand-held scan pans while it walks: the body-frame model
/// (last * (before^-1 last)) turned the walking direction with every pan, about 0.2 cm per frame
/// at 4 cm and 3 degrees per frame, which is what the degeneracy guard then kept.
Eigen::Isometry3d PredictConstantVelocity(const Eigen::Isometry3d& before,
                                          const Eigen::Isometry3d& last);

/// The pose to pass as `before` with `pose` as `last` to PredictConstantVelocity so that it
/// repeats the velocity (before -> last) moved towards the step (last -> pose) by at most
/// `max_translation` (m, in the world frame) and `max_rotation` (rad); 0 = unlimited. Within
/// both limits that is `last` itself; `limited`, when given, says whether a limit applied.
Eigen::Isometry3d LimitVelocityChange(const Eigen::Isometry3d& before,
                                      const Eigen::Isometry3d& last, const Eigen::Isometry3d& pose,
                                      double max_translation, double max_rotation,
                                      bool* limited = nullptr);

/// The pose a fraction s of the way from a to b (translation linear, rotation by slerp).
Eigen::Isometry3d Interpolate(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double s);

/// Rotation angle of a pose, in radians.
double RotationAngle(const Eigen::Isometry3d& pose);

}  // namespace utto::recon

#pragma once
// The 6x6 information matrix of point-to-plane alignment (docs/method.md §1.1): the Jacobian row of
// one correspondence with respect to a twist (rotation vector about a centre, then translation),
// and the matrix's eigen-decomposition in coordinates where rotations are lengths at the mean
// lever arm. ICP's degeneracy guard (recon/icp.cpp) and the view planner's observability
// (synth/view_planner.cpp) both read the latter.

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <optional>

namespace utto::core {

/// d(n . (exp(xi) p)) / d(omega, t) at xi = 0 for a point at `lever` from the rotation's centre
/// with plane normal `normal`: the row (lever x normal, normal) of J.
template <typename Scalar>
Eigen::Matrix<Scalar, 6, 1> PointToPlaneJacobian(const Eigen::Matrix<Scalar, 3, 1>& lever,
                                                 const Eigen::Matrix<Scalar, 3, 1>& normal) {
    const Eigen::Matrix<Scalar, 3, 1> ln = lever.cross(normal);
    Eigen::Matrix<Scalar, 6, 1> j;
    j << ln.x(), ln.y(), ln.z(), normal.x(), normal.y(), normal.z();
    return j;
}

/// The information matrix H = sum w J^T J rescaled so that rotations are lengths at the mean
/// lever arm: D H D with D = diag(s, s, s, 1, 1, 1), s = sqrt(trace(H_tt) / trace(H_rr)).
struct LeverArmScaledInformation {
    Eigen::Matrix<double, 6, 1> scale;                                 ///< D's diagonal
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eigen;  ///< of D H D, ascending
};

/// The decomposition of `h` in lever-arm coordinates; empty when either 3x3 trace is not
/// positive (no rotational or no translational information).
inline std::optional<LeverArmScaledInformation> ScaleByLeverArm(
    const Eigen::Matrix<double, 6, 6>& h) {
    const double tt = h.bottomRightCorner<3, 3>().trace(), tr = h.topLeftCorner<3, 3>().trace();
    if (!(tt > 0) || !(tr > 0)) return std::nullopt;
    LeverArmScaledInformation s;
    s.scale.head<3>().setConstant(std::sqrt(tt / tr));
    s.scale.tail<3>().setOnes();
    s.eigen.compute(s.scale.asDiagonal() * h * s.scale.asDiagonal());
    return s;
}

}  // namespace utto::core

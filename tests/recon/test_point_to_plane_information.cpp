// utto/core/point_to_plane_information.hpp: the Jacobian row against central differences of the
// point-to-plane residual, and the lever-arm scaling against hand-made matrices.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "utto/core/point_to_plane_information.hpp"

namespace utto {
namespace {

using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Vector6d = Eigen::Matrix<double, 6, 1>;

// n . (R(omega) lever + t): the residual of a point at `lever` from the rotation's centre.
double Residual(const Vector6d& xi, const Eigen::Vector3d& lever, const Eigen::Vector3d& n) {
    const Eigen::Vector3d omega = xi.head<3>();
    const double angle = omega.norm();
    const Eigen::Matrix3d r = angle > 0 ? Eigen::AngleAxisd(angle, omega / angle).toRotationMatrix()
                                        : Eigen::Matrix3d::Identity();
    return n.dot(r * lever + xi.tail<3>());
}

TEST(PointToPlaneInformation, JacobianMatchesCentralDifferences) {
    const Eigen::Vector3d lever(0.7, -1.2, 2.5), n = Eigen::Vector3d(0.3, 0.5, -0.8).normalized();
    const Vector6d j = core::PointToPlaneJacobian(lever, n);
    constexpr double h = 1e-6;
    for (int i = 0; i < 6; ++i) {
        const Vector6d e = Vector6d::Unit(i) * h;
        const double fd = (Residual(e, lever, n) - Residual(-e, lever, n)) / (2 * h);
        EXPECT_NEAR(j(i), fd, 1e-8) << "component " << i;
    }
    const Eigen::Vector3f jf =
        core::PointToPlaneJacobian(lever.cast<float>().eval(), n.cast<float>().eval()).head<3>();
    EXPECT_NEAR((jf.cast<double>() - j.head<3>()).norm(), 0.0, 1e-6);
}

TEST(PointToPlaneInformation, ScalingMakesRotationsLengths) {
    // Rotational information 4x the translational per axis: the mean lever arm is 2 m, so the
    // rotations scale by 1/2 and every direction carries the same information.
    Matrix6d h = Matrix6d::Zero();
    h.diagonal() << 4, 4, 4, 1, 1, 1;
    const auto s = core::ScaleByLeverArm(h);
    ASSERT_TRUE(s.has_value());
    EXPECT_DOUBLE_EQ(s->scale(0), 0.5);
    EXPECT_DOUBLE_EQ(s->scale(5), 1.0);
    for (int i = 0; i < 6; ++i) EXPECT_NEAR(s->eigen.eigenvalues()(i), 1.0, 1e-12);
    // One translation unconstrained: the smallest eigenvalue is 0 and its vector that direction.
    h(4, 4) = 0;
    const auto d = core::ScaleByLeverArm(h);
    ASSERT_TRUE(d.has_value());
    EXPECT_NEAR(d->eigen.eigenvalues()(0), 0.0, 1e-12);
    EXPECT_NEAR(std::abs(d->eigen.eigenvectors().col(0)(4)), 1.0, 1e-12);
    EXPECT_FALSE(core::ScaleByLeverArm(Matrix6d::Zero()).has_value());
    h.topLeftCorner<3, 3>().setZero();
    EXPECT_FALSE(core::ScaleByLeverArm(h).has_value());
}

}  // namespace
}  // namespace utto

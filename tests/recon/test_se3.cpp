// The constant-velocity prediction on motions whose next pose is known: a walk in a straight line
// while panning (the translation's velocity is constant in the world, not in the camera), and a
// steady turn on the spot; and a velocity that follows a jump of the fit only by its limit.
#include <gtest/gtest.h>

#include <cmath>

#include "utto/recon/se3.hpp"

using namespace utto::recon;

namespace {

Eigen::Isometry3d Pose(double x, double yaw) {
    Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
    p.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitY()).toRotationMatrix();
    p.translation() = Eigen::Vector3d(x, 0.0, 0.0);
    return p;
}

}  // namespace

TEST(Se3, ConstantVelocityWalksStraightWhilePanning) {
    const double step = 0.04, pan = 3.0 * M_PI / 180.0;
    const Eigen::Isometry3d p = PredictConstantVelocity(Pose(0.0, 0.0), Pose(step, pan));
    const Eigen::Isometry3d truth = Pose(2 * step, 2 * pan);
    EXPECT_LT((p.translation() - truth.translation()).norm(), 1e-12);
    EXPECT_LT(RotationAngle(truth.inverse() * p), 1e-9);
    // The body-frame model would have turned the walk with the pan: 4 cm x sin(3 deg) = 2 mm off.
    const Eigen::Isometry3d body = Pose(step, pan) * (Pose(0.0, 0.0).inverse() * Pose(step, pan));
    EXPECT_GT((body.translation() - truth.translation()).norm(), 0.0019);
}

TEST(Se3, ConstantVelocityTurnsOnTheSpot) {
    const Eigen::Isometry3d p = PredictConstantVelocity(Pose(0.5, 0.1), Pose(0.5, 0.15));
    EXPECT_LT((p.translation() - Eigen::Vector3d(0.5, 0, 0)).norm(), 1e-12);
    EXPECT_LT(RotationAngle(Pose(0.5, 0.2).inverse() * p), 1e-9);
    EXPECT_NEAR(p.linear().determinant(), 1.0, 1e-12);
}

// Interpolation between two poses: the ends, and halfway along a straight walk while panning.
TEST(Se3, InterpolateBetweenTwoPoses) {
    const Eigen::Isometry3d a = Pose(0.1, 0.2), b = Pose(0.5, 0.4);
    EXPECT_TRUE(Interpolate(a, b, 0.0).isApprox(a, 1e-12));
    EXPECT_TRUE(Interpolate(a, b, 1.0).isApprox(b, 1e-12));
    const Eigen::Isometry3d half = Interpolate(a, b, 0.5);
    EXPECT_LT((half.translation() - Pose(0.3, 0.3).translation()).norm(), 1e-12);
    EXPECT_LT(RotationAngle(Pose(0.3, 0.3).inverse() * half), 1e-9);
}

TEST(Se3, LimitedVelocityChangeFollowsAJumpOnlyByTheLimit) {
    const Eigen::Isometry3d before = Pose(0.0, 0.0), last = Pose(0.02, 0.0);
    // Within the limits the velocity is the step itself: the base is the last pose.
    Eigen::Isometry3d pose = Pose(0.045, 0.01);
    bool limited = true;
    Eigen::Isometry3d base =
        LimitVelocityChange(before, last, pose, 0.01, 1.5 * M_PI / 180.0, &limited);
    EXPECT_TRUE(base.isApprox(last, 1e-15));
    EXPECT_FALSE(limited);
    // A fit 6 cm sideways of a 2 cm/frame walk moves the velocity by 1 cm: the next prediction
    // steps 2 cm forward and 1 cm sideways from it.
    pose = last;
    pose.translation() += Eigen::Vector3d(0.02, 0.06, 0.0);
    base = LimitVelocityChange(before, last, pose, 0.01, 0.0, &limited);
    EXPECT_TRUE(limited);
    const Eigen::Isometry3d next = PredictConstantVelocity(base, pose);
    EXPECT_LT((next.translation() - pose.translation() - Eigen::Vector3d(0.02, 0.01, 0.0)).norm(),
              1e-12);
    EXPECT_LT(RotationAngle(next.inverse() * pose), 1e-12);
    // Turning 1 deg a frame, then a fit 5 deg on (4 more than the velocity): the next step turns
    // 1 + 1.5 deg.
    const double deg = M_PI / 180.0;
    const Eigen::Isometry3d turn =
        LimitVelocityChange(Pose(0.5, 0.0), Pose(0.5, 1 * deg), Pose(0.5, 6 * deg), 0.0, 1.5 * deg);
    const Eigen::Isometry3d turned = PredictConstantVelocity(turn, Pose(0.5, 6 * deg));
    EXPECT_LT(RotationAngle(Pose(0.5, 8.5 * deg).inverse() * turned), 1e-9);
    EXPECT_LT((turned.translation() - Eigen::Vector3d(0.5, 0, 0)).norm(), 1e-12);
    // 0 and 0: no limit, the base is the last pose.
    EXPECT_TRUE(LimitVelocityChange(before, last, pose, 0.0, 0.0).isApprox(last, 1e-15));
}

// Umeyama alignment against a known similarity; ATE/RPE on synthetic trajectories.
#include <gtest/gtest.h>

#include <random>

#include "utto/recon/se3.hpp"
#include "utto/recon/trajectory_metrics.hpp"

using namespace utto::recon;

TEST(Umeyama, RecoversKnownSimilarity) {
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-2, 2);
    Eigen::Matrix3Xd src(3, 50);
    for (int i = 0; i < 50; ++i) src.col(i) = Eigen::Vector3d(u(rng), u(rng), u(rng));
    const Eigen::Matrix3d r =
        Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
    const Eigen::Vector3d t(0.3, -1.2, 2.0);
    const double s = 1.7;
    const Eigen::Matrix3Xd dst = ((s * r * src).colwise() + t);
    const Alignment sim = UmeyamaAlignment(src, dst, true);
    EXPECT_NEAR(sim.scale, s, 1e-9);
    EXPECT_LT((sim.rotation - r).norm(), 1e-9);
    EXPECT_LT((sim.translation - t).norm(), 1e-9);
    const Alignment rigid = UmeyamaAlignment(src, ((r * src).colwise() + t).eval(), false);
    EXPECT_DOUBLE_EQ(rigid.scale, 1.0);
    EXPECT_LT((rigid.rotation - r).norm(), 1e-9);
    EXPECT_NEAR(rigid.rotation.determinant(), 1.0, 1e-12);
}

TEST(Umeyama, NeverReturnsAReflection) {
    Eigen::Matrix3Xd src(3, 4), dst(3, 4);
    src << 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1;
    dst = src;
    dst.row(2) *= -1;  // a mirror image: the best rotation is not the reflection
    EXPECT_NEAR(UmeyamaAlignment(src, dst, false).rotation.determinant(), 1.0, 1e-12);
}

TEST(TrajectoryErrors, ZeroForRigidlyMovedCopyAndKnownForOffsets) {
    std::vector<Eigen::Isometry3d> ref, est;
    Vector6d offset;
    offset << 0.1, -0.4, 0.2, 1.0, 2.0, -0.5;
    const Eigen::Isometry3d world = ExpTwist(offset);
    for (int i = 0; i < 30; ++i) {
        Vector6d xi;
        xi << 0.01 * i, 0.02 * std::sin(i * 0.3), 0, 0.05 * i, 0.01 * i * i * 0.1,
            std::cos(i * 0.2);
        ref.push_back(ExpTwist(xi));
        est.push_back(world * ref.back());
    }
    const std::vector<bool> valid(30, true);
    TrajectoryErrors e = EvaluateTrajectory(est, ref, valid);
    EXPECT_EQ(e.pairs, 30);
    EXPECT_LT(e.ate_rmse, 1e-9);
    EXPECT_LT(e.rpe_trans_rmse, 1e-9);
    // Alternating +/- 1 cm along z on top of a rigid motion: ATE RMSE is 1 cm after alignment.
    for (int i = 0; i < 30; ++i)
        est[i].translation() += world.linear() * Eigen::Vector3d(0, 0, i % 2 ? 0.01 : -0.01);
    e = EvaluateTrajectory(est, ref, valid);
    EXPECT_NEAR(e.ate_rmse, 0.01, 2e-4);
    EXPECT_NEAR(e.rpe_trans_rmse, 0.02, 2e-4);
}

// A straight walk (the first frames of TUM fr1/xyz, a few Replica frames): the positions alone
// leave the rotation about the walk's line to the noise, the whole poses do not.
TEST(TrajectoryErrors, PoseAlignmentHoldsOnAStraightWalk) {
    const Eigen::Isometry3d truth =
        Eigen::Translation3d(0.4, -1.0, 1.3) *
        Eigen::AngleAxisd(0.9, Eigen::Vector3d(1, -2, 0.5).normalized());
    std::mt19937 rng(5);
    std::normal_distribution<double> noise(0.0, 0.002);
    std::vector<Eigen::Isometry3d> est, ref;
    for (int i = 0; i < 30; ++i) {
        Eigen::Isometry3d r = Eigen::Translation3d(0.01 * i, 0.0, 1.5) *
                              Eigen::AngleAxisd(0.02 * i, Eigen::Vector3d::UnitY());
        ref.push_back(r);
        Eigen::Isometry3d e = truth.inverse() * r;
        e.translation() += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
        est.push_back(e);
    }
    const TrajectoryErrors e = EvaluateTrajectory(est, ref, std::vector<bool>(30, true));
    EXPECT_LT(e.position_spread, 1e-9);
    EXPECT_LT(e.position_spread, kMinAlignmentSpread);
    const Eigen::Isometry3d off = truth.inverse() * e.pose_alignment;
    EXPECT_LT(RotationAngle(off) * 180.0 / M_PI, 0.2);
    EXPECT_LT(off.translation().norm(), 0.005);
    EXPECT_GT(RotationAngle(truth.inverse() * e.alignment) * 180.0 / M_PI,
              1.0);  // the positions' alignment turns
    // Spread out, both alignments agree with the truth.
    for (int i = 0; i < 30; ++i) {
        ref[static_cast<size_t>(i)].translation() +=
            Eigen::Vector3d(0.0, std::sin(0.3 * i), std::cos(0.2 * i));
        est[static_cast<size_t>(i)] = truth.inverse() * ref[static_cast<size_t>(i)];
    }
    const TrajectoryErrors w = EvaluateTrajectory(est, ref, std::vector<bool>(30, true));
    EXPECT_GT(w.position_spread, kMinAlignmentSpread);
    // An angle from the trace, acos((trace - 1) / 2), cannot resolve less than about
    // sqrt(2 * 2.2e-16) = 2e-8 rad: the bound is five times that.
    EXPECT_LT(RotationAngle(truth.inverse() * w.alignment), 1e-7);
    EXPECT_LT(RotationAngle(truth.inverse() * w.pose_alignment), 1e-7);
}

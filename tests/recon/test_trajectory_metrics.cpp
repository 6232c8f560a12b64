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
    const Eigen::Matrix3d r = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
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
        xi << 0.01 * i, 0.02 * std::sin(i * 0.3), 0, 0.05 * i, 0.01 * i * i * 0.1, std::cos(i * 0.2);
        ref.push_back(ExpTwist(xi));
        est.push_back(world * ref.back());
    }
    const std::vector<bool> valid(30, true);
    TrajectoryErrors e = EvaluateTrajectory(est, ref, valid);
    EXPECT_EQ(e.pairs, 30);
    EXPECT_LT(e.ate_rmse, 1e-9);
    EXPECT_LT(e.rpe_trans_rmse, 1e-9);
    // Alternating +/- 1 cm along z on top of a rigid motion: ATE RMSE is 1 cm after alignment.
    for (int i = 0; i < 30; ++i) est[i].translation() += world.linear() * Eigen::Vector3d(0, 0, i % 2 ? 0.01 : -0.01);
    e = EvaluateTrajectory(est, ref, valid);
    EXPECT_NEAR(e.ate_rmse, 0.01, 2e-4);
    EXPECT_NEAR(e.rpe_trans_rmse, 0.02, 2e-4);
}

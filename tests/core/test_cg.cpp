#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <random>
#include <utility>

#include "utto/core/cg.hpp"
#include "utto/core/consistency_system.hpp"
#include "utto/core/graph.hpp"

namespace utto {
namespace {

struct Problem {
    std::vector<float> w;
    core::SparseGraph geo, sem;
    core::Points3f positions;
};

Problem RandomProblem(int64_t n, uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    Problem p;
    p.positions.resize(n, 3);
    for (int64_t i = 0; i < n; ++i) p.positions.row(i) << u(rng), u(rng), u(rng);
    p.w.resize(static_cast<size_t>(n));
    for (float& x : p.w) x = 0.05f + 0.95f * u(rng) * u(rng);
    core::GeometricGraphOptions go;
    go.k = 5;
    p.geo = core::BuildGeometricGraph(p.positions, core::Points3f(), core::Faces3i(), go);
    core::FeatureGraphOptions so;
    so.k = 4;
    p.sem = core::BuildFeatureGraph(core::MatrixXfR::Random(n, 5), p.positions, so);
    return p;
}

TEST(ConsistencySystem, DenseFormIsWPlusLaplacians) {
    const Problem p = RandomProblem(60, 1);
    const core::ConsistencySystem sys(p.w, p.geo, 1.3, p.sem, 0.7);
    const Eigen::MatrixXd a = sys.Dense();
    Eigen::MatrixXd want = Eigen::MatrixXd::Zero(60, 60);
    for (int i = 0; i < 60; ++i) want(i, i) = p.w[static_cast<size_t>(i)];
    for (const auto& [g, lambda] : {std::pair{&p.geo, 1.3}, std::pair{&p.sem, 0.7}}) {
        for (int i = 0; i < 60; ++i) {
            for (int64_t e = g->row_ptr[static_cast<size_t>(i)];
                 e < g->row_ptr[static_cast<size_t>(i) + 1]; ++e) {
                const int j = g->col[static_cast<size_t>(e)];
                const double s = lambda * g->weight[static_cast<size_t>(e)];
                want(i, j) -= s;
                want(i, i) += s;
            }
        }
    }
    // Off-diagonal entries are stored in single precision: within float rounding of the weights.
    EXPECT_LT((a - want).cwiseAbs().maxCoeff(), 1e-6);
    EXPECT_EQ((a - a.transpose()).cwiseAbs().maxCoeff(), 0.0);
    // A 1 = w: the Laplacians vanish on constants (this is why X* rows sum to one).
    const Eigen::VectorXd ones = Eigen::VectorXd::Ones(60);
    for (int i = 0; i < 60; ++i) EXPECT_NEAR((a * ones)[i], p.w[static_cast<size_t>(i)], 1e-12);
}

TEST(BlockCg, MatchesDenseLdltOnRandomGraphs) {
    for (uint32_t seed : {2u, 3u, 4u}) {
        const int64_t n = 150;
        const Problem p = RandomProblem(n, seed);
        const core::ConsistencySystem sys(p.w, p.geo, 1.0, p.sem, 0.5);
        // Right-hand sides W Y with random rows of Y on the simplex.
        core::MatrixXfR y = core::MatrixXfR::Random(n, 7).cwiseAbs();
        for (int64_t i = 0; i < n; ++i) y.row(i) /= y.row(i).sum();
        const core::MatrixXdR b = sys.RightHandSide(y);
        core::MatrixXdR x = y.cast<double>();
        core::CgWorkspace work;
        core::CgOptions opt;
        opt.relative_tolerance = 1e-12;
        const core::CgSummary s = core::BlockCg(sys, b, x, work, opt);
        EXPECT_EQ(s.termination, core::CgTermination::kConverged) << s.BriefReport();
        EXPECT_LE(s.relative_residual, 1e-12);
        const Eigen::MatrixXd dense =
            Eigen::LDLT<Eigen::MatrixXd>(sys.Dense()).solve(Eigen::MatrixXd(b));
        EXPECT_LT((Eigen::MatrixXd(x) - dense).cwiseAbs().maxCoeff(), 1e-9);
        for (int64_t i = 0; i < n; ++i) {
            EXPECT_NEAR(x.row(i).sum(), 1.0, 1e-6);  // rows on the simplex (Y itself is float)
            EXPECT_GE(x.row(i).minCoeff(), -1e-12);
        }
    }
}

TEST(BlockCg, ReportsMaxIterationsAndWarmStartHelps) {
    const Problem p = RandomProblem(400, 5);
    const core::ConsistencySystem sys(p.w, p.geo, 5.0, p.sem, 5.0);
    core::MatrixXfR y = core::MatrixXfR::Random(400, 3).cwiseAbs();
    const core::MatrixXdR b = sys.RightHandSide(y);
    core::CgWorkspace work;
    core::CgOptions opt;
    opt.max_iterations = 2;
    core::MatrixXdR x = core::MatrixXdR::Zero(400, 3);
    core::CgSummary s = core::BlockCg(sys, b, x, work, opt);
    EXPECT_EQ(s.termination, core::CgTermination::kMaxIterations);
    EXPECT_EQ(s.iterations, 2);
    EXPECT_GT(s.relative_residual, opt.relative_tolerance);
    opt.max_iterations = 1000;
    core::MatrixXdR cold = core::MatrixXdR::Zero(400, 3);
    const core::CgSummary cs = core::BlockCg(sys, b, cold, work, opt);
    core::MatrixXdR warm = cold;  // start at the solution: no iterations needed
    const core::CgSummary ws = core::BlockCg(sys, b, warm, work, opt);
    EXPECT_EQ(cs.termination, core::CgTermination::kConverged);
    EXPECT_EQ(ws.iterations, 0);
    EXPECT_GT(cs.iterations, 3);
}

/// An indefinite operator: CG must name the breakdown instead of returning garbage as converged.
class Indefinite final : public core::BlockOperator {
  public:
    [[nodiscard]] int64_t Rows() const override { return 2; }
    void Apply(const core::MatrixXdR& x, core::MatrixXdR& y) const override {
        y.row(0) = x.row(0);
        y.row(1) = -x.row(1);
    }
    void Precondition(const core::MatrixXdR& r, core::MatrixXdR& z) const override { z = r; }
};

TEST(BlockCg, DetectsBreakdown) {
    core::MatrixXdR b(2, 1);
    b << 1.0, 1.0;
    core::MatrixXdR x = core::MatrixXdR::Zero(2, 1);
    core::CgWorkspace work;
    const core::CgSummary s = core::BlockCg(Indefinite(), b, x, work, core::CgOptions());
    EXPECT_EQ(s.termination, core::CgTermination::kBreakdown);
    EXPECT_FALSE(s.IsUsable());
    EXPECT_NE(s.BriefReport().find("breakdown"), std::string::npos);
}

/// A dense SPD operator whose single-precision product is deliberately off by a relative 1e-4
/// (as a faulty low-precision kernel would be): the CG recursion then converges to the wrong
/// system, and only the check of the true residual in double can notice.
class PerturbedSingle final : public core::BlockOperator {
  public:
    explicit PerturbedSingle(Eigen::MatrixXd a) : a_(std::move(a)), inv_(a_.rows()) {
        for (int64_t i = 0; i < a_.rows(); ++i) inv_[i] = 1.0 / a_(i, i);
        perturbed_ = a_;
        for (int64_t i = 0; i < a_.rows(); ++i) {
            for (int64_t j = 0; j < a_.cols(); ++j)
                perturbed_(i, j) *= 1.0 + 1e-4 * std::sin(static_cast<double>(7 * i + 3 * j));
        }
    }
    [[nodiscard]] int64_t Rows() const override { return a_.rows(); }
    void Apply(const core::MatrixXdR& x, core::MatrixXdR& y) const override { y = a_ * x; }
    void Precondition(const core::MatrixXdR& r, core::MatrixXdR& z) const override {
        z = inv_.asDiagonal() * r;
    }
    [[nodiscard]] const double* InverseDiagonal() const override { return inv_.data(); }
    [[nodiscard]] bool HasSingleApply() const override { return true; }
    void ApplyDotSingle(const core::MatrixXfR& x, core::MatrixXfR& y,
                        Eigen::VectorXd& dots) const override {
        const core::MatrixXdR yd = perturbed_ * x.cast<double>();
        dots = core::ColumnDots(x.cast<double>(), yd);
        y = yd.cast<float>();
    }

  private:
    Eigen::MatrixXd a_, perturbed_;
    Eigen::VectorXd inv_;
};

TEST(BlockCg, RestartsFromTheTrueResidualWhenTheRecursionIsOptimistic) {
    const Problem p = RandomProblem(120, 9);
    const core::ConsistencySystem sys(p.w, p.geo, 1.0, p.sem, 0.5);
    const PerturbedSingle op(sys.Dense());
    core::MatrixXfR y = core::MatrixXfR::Random(120, 4).cwiseAbs();
    const core::MatrixXdR b = sys.RightHandSide(y);
    core::MatrixXdR x = y.cast<double>();
    core::CgWorkspace work;
    core::CgOptions opt;
    opt.relative_tolerance = 1e-8;
    const core::CgSummary s = core::BlockCg(op, b, x, work, opt);
    EXPECT_EQ(s.termination, core::CgTermination::kConverged) << s.BriefReport();
    EXPECT_GE(s.restarts, 1);
    EXPECT_LE(s.relative_residual, 1e-8);  // the true residual, recomputed in double
    const Eigen::MatrixXd dense =
        Eigen::LDLT<Eigen::MatrixXd>(sys.Dense()).solve(Eigen::MatrixXd(b));
    EXPECT_LT((Eigen::MatrixXd(x) - dense).cwiseAbs().maxCoeff(), 1e-6);
    EXPECT_NE(s.BriefReport().find("restart"), std::string::npos);
}

TEST(BlockCg, ColumnDotsAreReproducible) {
    core::MatrixXdR a = core::MatrixXdR::Random(10000, 5), b = core::MatrixXdR::Random(10000, 5);
    const Eigen::VectorXd d1 = core::ColumnDots(a, b), d2 = core::ColumnDots(a, b);
    EXPECT_EQ(d1, d2);
    for (int c = 0; c < 5; ++c) EXPECT_NEAR(d1[c], a.col(c).dot(b.col(c)), 1e-9);
}

}  // namespace
}  // namespace utto

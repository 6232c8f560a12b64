#pragma once
// Preconditioned conjugate gradients for SPD systems with many right-hand sides (METHOD §2.3).
// All columns of the V x C block are iterated together, each with its own step sizes, sharing one
// operator application per iteration. The caller owns the workspace, so the loop never allocates.

#include <nlohmann/json_fwd.hpp>
#include <string>

#include "utto/core/types.hpp"

namespace utto::core {

/// A symmetric positive definite operator on row-major V x C blocks.
class BlockOperator {
  public:
    virtual ~BlockOperator() = default;
    [[nodiscard]] virtual int64_t Rows() const = 0;
    /// y = A x.
    virtual void Apply(const MatrixXdR& x, MatrixXdR& y) const = 0;
    /// z = M^{-1} r for a symmetric positive definite preconditioner M.
    virtual void Precondition(const MatrixXdR& r, MatrixXdR& z) const = 0;
    /// y = A x and dots = ColumnDots(x, y) (same fixed row blocks). Operators may fuse the two.
    virtual void ApplyDot(const MatrixXdR& x, MatrixXdR& y, Eigen::VectorXd& dots) const;
    /// 1 / diag(M) when the preconditioner is Jacobi, else nullptr: BlockCg then folds the
    /// preconditioner into its vector updates instead of calling Precondition.
    [[nodiscard]] virtual const double* InverseDiagonal() const { return nullptr; }
    /// True when ApplyDotSingle is implemented: with a Jacobi preconditioner BlockCg then keeps its
    /// search direction p and the product A p in single precision (half the memory traffic of the
    /// matrix product and of the vectors it touches; the iterate and the residual stay double).
    /// The operator may compute that product in lower precision: BlockCg confirms convergence on
    /// the true residual in double (see BlockCg).
    [[nodiscard]] virtual bool HasSingleApply() const { return false; }
    /// ApplyDot in single precision: y = A x rounded to float; dots = x . (A x) in double, from
    /// the product before rounding.
    virtual void ApplyDotSingle(const MatrixXfR& x, MatrixXfR& y, Eigen::VectorXd& dots) const;
};

/// Rows per block of every reduction over rows (ColumnDots, ApplyDot): fixed, so sums do not
/// depend on the thread count.
constexpr int64_t kCgRowBlock = 2048;

struct CgOptions {
    double relative_tolerance = 1e-6;  ///< stop a column when |b - A x| <= tol * |b|
    int max_iterations = 1000;
    int residual_refresh = 50;  ///< recompute the true residual b - A x every this many iterations
    void Validate() const;
    /// The fields under their names, for run records.
    [[nodiscard]] nlohmann::json ToJson() const;
};

enum class CgTermination { kConverged, kMaxIterations, kBreakdown, kNonFinite };

/// What happened in a solve. `relative_residual` is the largest true relative residual over
/// columns, recomputed from b - A x at the end.
struct CgSummary {
    CgTermination termination = CgTermination::kMaxIterations;
    int iterations = 0;
    double relative_residual = 0.0;
    double initial_relative_residual = 0.0;
    int columns = 0;
    int columns_converged = 0;
    int restarts = 0;  ///< restarts from the true residual after the recursion claimed convergence
    std::string message;
    [[nodiscard]] std::string BriefReport() const;
    /// Termination, iterations, residuals and restarts, for run records.
    [[nodiscard]] nlohmann::json ToJson() const;
    [[nodiscard]] bool IsUsable() const {
        return termination == CgTermination::kConverged ||
               termination == CgTermination::kMaxIterations;
    }
};

/// Scratch blocks for BlockCg, sized V x C by Resize() (z stays empty on the Jacobi path).
struct CgWorkspace {
    MatrixXdR r, z, p, q;
    MatrixXfR p_single;  ///< the search direction on the single-precision path (p then stays empty)
    MatrixXfR q_single;  ///< A p on the single-precision path
    void Resize(int64_t rows, int64_t cols);
};

/// Solves A X = B column by column from the initial guess in `x` (warm start). When the recursion
/// says every column has converged, the true residual B - A X is recomputed with Apply (double);
/// columns still above the tolerance restart from it (p = z), at most 3 times (`restarts`).
CgSummary BlockCg(const BlockOperator& a, const MatrixXdR& b, MatrixXdR& x, CgWorkspace& work,
                  const CgOptions& options);

/// Column sums of a .* b in fixed-size row blocks reduced in index order (bit-reproducible for
/// any thread count).
Eigen::VectorXd ColumnDots(const MatrixXdR& a, const MatrixXdR& b);

const char* ToString(CgTermination t);

}  // namespace utto::core

#pragma once
// The linear system of the UTTO objective (paper Eq. 1, METHOD §2.3):
//   (W + lambda_g L_g + lambda_s L_s) X = W Y~,  L = D - S,
// stored as one CSR matrix whose off-diagonal pattern is the union of both graphs.

#include <Eigen/Core>
#include <vector>

#include "utto/core/cg.hpp"
#include "utto/core/graph.hpp"

namespace utto::core {

class ConsistencySystem final : public BlockOperator {
  public:
    /// `weights` are the data-term weights w_v (> 0); either graph may be empty (no edges).
    ConsistencySystem(const std::vector<float>& weights, const SparseGraph& geo, double lambda_g,
                      const SparseGraph& sem, double lambda_s);

    [[nodiscard]] int64_t Rows() const override { return static_cast<int64_t>(diag_.size()); }
    void Apply(const MatrixXdR& x, MatrixXdR& y) const override;
    /// Jacobi: z = r / diag(A).
    void Precondition(const MatrixXdR& r, MatrixXdR& z) const override;
    /// A x and its column dots with x in one pass over the matrix.
    void ApplyDot(const MatrixXdR& x, MatrixXdR& y, Eigen::VectorXd& dots) const override;
    [[nodiscard]] const double* InverseDiagonal() const override { return inv_diag_.data(); }
    [[nodiscard]] bool HasSingleApply() const override { return true; }
    void ApplyDotSingle(const MatrixXfR& x, MatrixXfR& y, Eigen::VectorXd& dots) const override;

    /// The right-hand side W Y~.
    [[nodiscard]] MatrixXdR RightHandSide(const MatrixXfR& y) const;
    /// A as a dense matrix (small systems, tests only).
    [[nodiscard]] Eigen::MatrixXd Dense() const;
    [[nodiscard]] int64_t NonZeros() const {
        return static_cast<int64_t>(col_.size() + diag_.size());
    }

  private:
    template <typename T, typename Y>
    void Multiply(const T* x, int64_t cols, Y& y, double* dots) const;

    std::vector<double> diag_, inv_diag_;
    std::vector<double> weights_;
    std::vector<int64_t> row_ptr_;
    std::vector<int32_t> col_;
    /// Off-diagonal entries -(lambda_g S^g_ij + lambda_s S^s_ij), stored in single precision (the
    /// affinities are single precision already); the diagonal is w + the sum of the stored values,
    /// so A 1 = w holds to double rounding.
    std::vector<float> val_;
};

}  // namespace utto::core

#pragma once
// The linear system of the UTTO objective (paper Eq. 1, METHOD §2.3):
//   (W + lambda_g L_g + lambda_s L_s) X = W Y~,  L = D - S,
// stored as one CSR matrix whose off-diagonal pattern is the union of both graphs.

#include <vector>

#include "utto/core/cg.hpp"
#include "utto/core/graph.hpp"

namespace utto {

class ConsistencySystem final : public BlockOperator {
public:
    /// `weights` are the data-term weights w_v (> 0); either graph may be empty (no edges).
    ConsistencySystem(const std::vector<float>& weights, const SparseGraph& geo, double lambda_g,
                      const SparseGraph& sem, double lambda_s);

    [[nodiscard]] int64_t Rows() const override { return static_cast<int64_t>(diag_.size()); }
    void Apply(const MatrixXdR& x, MatrixXdR& y) const override;
    /// Jacobi: z = r / diag(A).
    void Precondition(const MatrixXdR& r, MatrixXdR& z) const override;

    /// The right-hand side W Y~.
    [[nodiscard]] MatrixXdR RightHandSide(const MatrixXfR& y) const;
    /// A as a dense matrix (small systems, tests only).
    [[nodiscard]] Eigen::MatrixXd Dense() const;
    [[nodiscard]] int64_t NonZeros() const { return static_cast<int64_t>(col_.size() + diag_.size()); }

private:
    std::vector<double> diag_;
    std::vector<double> weights_;
    std::vector<int64_t> row_ptr_;
    std::vector<int32_t> col_;
    std::vector<double> val_;  ///< off-diagonal entries -(lambda_g S^g_ij + lambda_s S^s_ij)
};

}  // namespace utto

#pragma once
// Internal: approximate k-NN in a high-dimensional feature space (used by BuildFeatureGraph).
// Candidates come from windows along several space-filling-curve orders of low-dimensional
// coordinates (the leading principal components, each order under its own fixed rotation and
// shift), are ranked by the exact distance, and then improved by one "neighbours of neighbours"
// round. It costs O(m (orders * window + k^2) e) and touches memory in curve order.

#include "utto/core/knn.hpp"
#include "utto/core/types.hpp"

namespace utto::core::detail {

/// Approximate k nearest rows of `x` (m x e) for every row, itself excluded, sorted by exact
/// squared distance. `search` (m x p, 1 <= p <= 8) orders the rows; `window` rows on each side of
/// a row in each of the orders are its first candidates. Deterministic for any thread count.
KnnLists WindowedKnn(const MatrixXfR& x, const MatrixXfR& search, int k, int window);

}  // namespace utto::core::detail

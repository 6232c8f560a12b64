#pragma once
// Internal: exact self k-NN for low-dimensional point sets through a uniform grid (used by
// KnnSelf). Queries are answered cell by cell from the 3^dim block of cells around them, which
// keeps the candidates of neighbouring queries in cache and needs no tree traversal; a query whose
// k-th neighbour could lie outside its block is answered by the k-d tree instead.

#include "utto/core/knn.hpp"

namespace utto::core::detail {

/// Fills `out` (sized n x k, index -1) with the exact k nearest neighbours of every point, the
/// point itself excluded, for 2 <= dim <= 4. Returns false, leaving `out` untouched, when the data
/// do not suit a grid (e.g. most points coincide).
bool GridKnnSelf(const float* points, int64_t n, int dim, int k, const KdTree& tree, KnnLists* out);

}  // namespace utto::core::detail

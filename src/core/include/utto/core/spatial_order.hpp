#pragma once
// A spatially coherent vertex order (Morton / Z-order curve), so that graph neighbours sit close
// in memory: k-NN queries and the sparse solve then run from cache instead of random DRAM reads.

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cstdint>
#include <vector>

#include "utto/core/types.hpp"

namespace utto::core {

/// order[i] = the original index of the vertex placed at position i (sorted by Morton code on a
/// 2^21 grid over the bounding box; ties keep the original order).
std::vector<int32_t> MortonOrder(const Points3f& positions);

/// inverse[order[i]] = i.
std::vector<int32_t> InvertOrder(const std::vector<int32_t>& order);

/// Rows of `m` gathered in `order`: out.row(i) = m.row(order[i]).
template <typename M>
M GatherRows(const M& m, const std::vector<int32_t>& order) {
    M out(static_cast<Eigen::Index>(order.size()), m.cols());
    tbb::parallel_for(tbb::blocked_range<size_t>(0, order.size(), 4096),
                      [&](const tbb::blocked_range<size_t>& r) {
                          for (size_t i = r.begin(); i != r.end(); ++i)
                              out.row(static_cast<Eigen::Index>(i)) = m.row(order[i]);
                      });
    return out;
}

}  // namespace utto::core

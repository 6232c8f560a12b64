#include "utto/core/spatial_order.hpp"

#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <algorithm>

namespace utto::core {
namespace {
/// Spreads the low 21 bits of x so that two zero bits separate consecutive bits.
uint64_t Spread3(uint64_t x) {
    x &= 0x1FFFFF;
    x = (x | x << 32) & 0x1F00000000FFFFull;
    x = (x | x << 16) & 0x1F0000FF0000FFull;
    x = (x | x << 8) & 0x100F00F00F00F00Full;
    x = (x | x << 4) & 0x10C30C30C30C30C3ull;
    x = (x | x << 2) & 0x1249249249249249ull;
    return x;
}
}  // namespace

std::vector<int32_t> MortonOrder(const Points3f& positions) {
    const int64_t n = positions.rows();
    std::vector<int32_t> order(static_cast<size_t>(n));
    if (n == 0) return order;
    const Eigen::Vector3f lo = positions.colwise().minCoeff(), hi = positions.colwise().maxCoeff();
    const float extent = std::max((hi - lo).maxCoeff(), 1e-9f);
    const float scale = static_cast<float>((1 << 21) - 1) / extent;
    std::vector<std::pair<uint64_t, int32_t>> keys(static_cast<size_t>(n));
    tbb::parallel_for(int64_t{0}, n, [&](int64_t i) {
        const Eigen::Vector3f q = (positions.row(i).transpose() - lo) * scale;
        const auto key = Spread3(static_cast<uint64_t>(q.x())) |
                         Spread3(static_cast<uint64_t>(q.y())) << 1 |
                         Spread3(static_cast<uint64_t>(q.z())) << 2;
        keys[static_cast<size_t>(i)] = {key, static_cast<int32_t>(i)};
    });
    tbb::parallel_sort(keys.begin(),
                       keys.end());  // (key, index) pairs: ties keep the original order
    tbb::parallel_for(int64_t{0}, n, [&](int64_t i) {
        order[static_cast<size_t>(i)] = keys[static_cast<size_t>(i)].second;
    });
    return order;
}

std::vector<int32_t> InvertOrder(const std::vector<int32_t>& order) {
    std::vector<int32_t> inv(order.size());
    tbb::parallel_for(size_t{0}, order.size(), [&](size_t i) {
        inv[static_cast<size_t>(order[i])] = static_cast<int32_t>(i);
    });
    return inv;
}

}  // namespace utto::core

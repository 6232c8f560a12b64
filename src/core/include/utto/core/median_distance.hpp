#pragma once
// The median of distances given squared: the bandwidths of the graphs, the point spacing of the
// normal orientation and of the backbone's object context.

#include <algorithm>
#include <cmath>
#include <vector>

namespace utto::core {

/// The median of the distances whose squares are `squared` (0 when empty).
inline double MedianDistance(std::vector<float> squared) {
    if (squared.empty()) return 0.0;
    const auto mid = squared.begin() + static_cast<std::ptrdiff_t>(squared.size() / 2);
    std::nth_element(squared.begin(), mid, squared.end());
    return std::sqrt(static_cast<double>(*mid));
}

}  // namespace utto::core

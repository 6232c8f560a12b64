#pragma once
// Finiteness of float arrays at memory speed (header-only: the plugin modules use it too).

#include <bit>
#include <cstdint>

namespace utto::core {

/// True when row `row` (of `cols` floats) holds a NaN or an infinity. A float is non-finite
/// exactly when its exponent bits are all ones: an integer OR over the row, which vectorises
/// where std::isfinite with an early exit does not.
inline bool RowHasNonFinite(const float* row, int64_t cols) {
    uint32_t non_finite = 0;
    for (int64_t k = 0; k < cols; ++k) {
        const auto bits = std::bit_cast<uint32_t>(row[k]);
        non_finite |= static_cast<uint32_t>((bits & 0x7f800000u) == 0x7f800000u);
    }
    return non_finite != 0;
}

/// The first of rows [begin, end) of a row-major array of `cols` floats holding a NaN or an
/// infinity, or `end` when all are finite.
inline int64_t FirstNonFiniteRow(const float* data, int64_t begin, int64_t end, int64_t cols) {
    for (int64_t r = begin; r < end; ++r) {
        if (RowHasNonFinite(data + r * cols, cols)) return r;
    }
    return end;
}

}  // namespace utto::core

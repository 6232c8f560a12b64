#pragma once
// Internal: dot products of embedding rows with class prototypes, D = H T^T, for small C and
// large d. A register-blocked kernel (4 rows x 24 classes per step with AVX2, 8 rows x 32 classes
// with AVX-512 when the CPU has it, chosen at run time) that allocates nothing: the per-block
// Eigen GEMM it replaces packed and heap-allocated its panels on every call.

#include <algorithm>
#include <cstdint>
#include <type_traits>
#include <vector>
#if defined(__AVX2__) && defined(__FMA__)
#include <immintrin.h>
#endif

#include "utto/core/types.hpp"

namespace utto::core::detail {

constexpr int kClassTile = 24;     ///< classes per tile: 3 AVX2 registers per row
constexpr int kClassTile512 = 32;  ///< classes per tile: 2 AVX-512 registers per row

/// True when the CPU runs AVX-512F (checked once).
bool HasAvx512();

/// Prototypes transposed into tiles: tile j holds classes [w j, w j + w) as d rows of w floats,
/// w = 32 on AVX-512 machines, else 24.
class PackedPrototypes {
  public:
    /// width 0: the widest kernel this CPU runs (tests pass 24 or 32 to pick one).
    explicit PackedPrototypes(const MatrixXfR& t, int width = 0)
        : classes_(t.rows()),
          dim_(t.cols()),
          width_(width > 0     ? width
                 : HasAvx512() ? kClassTile512
                               : kClassTile) {
        tiles_ = (classes_ + width_ - 1) / width_;
        data_.assign(static_cast<size_t>(tiles_ * dim_ * width_), 0.0f);
        for (int64_t c = 0; c < classes_; ++c) {
            float* tile = data_.data() + (c / width_) * dim_ * width_;
            for (int64_t k = 0; k < dim_; ++k) tile[k * width_ + c % width_] = t(c, k);
        }
    }
    [[nodiscard]] int64_t classes() const { return classes_; }
    [[nodiscard]] int64_t dim() const { return dim_; }
    [[nodiscard]] int64_t tiles() const { return tiles_; }
    [[nodiscard]] int64_t width() const { return width_; }
    [[nodiscard]] const float* Tile(int64_t j) const { return data_.data() + j * dim_ * width_; }

  private:
    int64_t classes_, dim_, width_, tiles_ = 0;
    std::vector<float> data_;
};

/// The AVX-512 kernel (row_dots_avx512.cpp): out = H T^T for tiles of width 32; meanwhile it
/// prefetches the `prefetch_bytes` at `prefetch`, one cache line per step over d.
void RowDotsAvx512(const float* h, int64_t rows, int64_t ld, const PackedPrototypes& t, float* out,
                   const void* prefetch, int64_t prefetch_bytes);

#if defined(__AVX2__) && defined(__FMA__)
/// AVX2 + FMA: R rows x 24 classes held in 3R registers for the whole pass over d.
template <int R>
inline void DotsTile(const float* h, int64_t ld, const float* tile, int64_t d,
                     float (&acc)[R][kClassTile]) {
    __m256 a[R][3];
    for (int r = 0; r < R; ++r) a[r][0] = a[r][1] = a[r][2] = _mm256_setzero_ps();
    for (int64_t k = 0; k < d; ++k) {
        const float* t = tile + k * kClassTile;
        const __m256 t0 = _mm256_loadu_ps(t), t1 = _mm256_loadu_ps(t + 8),
                     t2 = _mm256_loadu_ps(t + 16);
        for (int r = 0; r < R; ++r) {
            const __m256 hv = _mm256_broadcast_ss(h + r * ld + k);
            a[r][0] = _mm256_fmadd_ps(hv, t0, a[r][0]);
            a[r][1] = _mm256_fmadd_ps(hv, t1, a[r][1]);
            a[r][2] = _mm256_fmadd_ps(hv, t2, a[r][2]);
        }
    }
    for (int r = 0; r < R; ++r) {
        _mm256_storeu_ps(acc[r], a[r][0]);
        _mm256_storeu_ps(acc[r] + 8, a[r][1]);
        _mm256_storeu_ps(acc[r] + 16, a[r][2]);
    }
}
#else
/// Portable version of the same kernel.
template <int R>
inline void DotsTile(const float* h, int64_t ld, const float* tile, int64_t d,
                     float (&acc)[R][kClassTile]) {
    for (int r = 0; r < R; ++r) {
        for (int c = 0; c < kClassTile; ++c) acc[r][c] = 0.0f;
    }
    for (int64_t k = 0; k < d; ++k) {
        const float* t = tile + k * kClassTile;
#pragma GCC unroll 4
        for (int r = 0; r < R; ++r) {
            const float hv = h[r * ld + k];
#pragma GCC unroll 24
            for (int c = 0; c < kClassTile; ++c) acc[r][c] += hv * t[c];
        }
    }
}
#endif

/// The tile loop of both kernels: out (rows x C, leading dimension C) = H T^T, where
/// tile(R, h, tile_data, acc) computes R rows x W classes into float acc[R][W].
template <int W, int R, typename Tile>
inline void RowDotsTiled(const float* h, int64_t rows, int64_t ld, const PackedPrototypes& t,
                         float* out, Tile&& tile) {
    const int64_t c = t.classes();
    for (int64_t j = 0; j < t.tiles(); ++j) {
        const int64_t c0 = j * W, width = std::min<int64_t>(W, c - c0);
        int64_t r = 0;
        for (; r + R <= rows; r += R) {
            float acc[R][W];
            tile(std::integral_constant<int, R>{}, h + r * ld, t.Tile(j), acc);
            for (int i = 0; i < R; ++i) std::copy_n(acc[i], width, out + (r + i) * c + c0);
        }
        for (; r < rows; ++r) {
            float acc[1][W];
            tile(std::integral_constant<int, 1>{}, h + r * ld, t.Tile(j), acc);
            std::copy_n(acc[0], width, out + r * c + c0);
        }
    }
}

/// out (rows x C, row-major, leading dimension C) = H[rows x d] (leading dimension ld) T^T. The
/// AVX-512 kernel also prefetches [prefetch, prefetch + prefetch_bytes): the rows the caller
/// needs next (the next view's block, which no hardware prefetcher can guess).
inline void RowDots(const float* h, int64_t rows, int64_t ld, const PackedPrototypes& t, float* out,
                    const void* prefetch = nullptr, int64_t prefetch_bytes = 0) {
    if (t.width() == kClassTile512) {
        RowDotsAvx512(h, rows, ld, t, out, prefetch, prefetch_bytes);
        return;
    }
    RowDotsTiled<kClassTile, 4>(h, rows, ld, t, out,
                                [&](auto r, const float* hr, const float* tile, auto& acc) {
                                    DotsTile<decltype(r)::value>(hr, ld, tile, t.dim(), acc);
                                });
}

}  // namespace utto::core::detail

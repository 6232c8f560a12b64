// The AVX-512 variant of RowDots, compiled for AVX-512F through a target attribute so that the
// rest of the project keeps its baseline; RowDots calls it only when the CPU has it. Off x86-64
// HasAvx512() is false and the kernel is never called.
#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include <algorithm>

#include "row_dots.hpp"

namespace utto::core::detail {

#if defined(__x86_64__)

bool HasAvx512() {
    static const bool has = __builtin_cpu_supports("avx512f");
    return has;
}

namespace {

/// R rows x 32 classes in 2R zmm accumulators for the whole pass over d.
template <int R>
__attribute__((target("avx512f"))) void DotsTile512(const float* h, int64_t ld, const float* tile,
                                                    int64_t d, float (&acc)[R][kClassTile512],
                                                    const char* pf, int64_t pf_n) {
    __m512 a[R][2];
    for (int r = 0; r < R; ++r) a[r][0] = a[r][1] = _mm512_setzero_ps();
    for (int64_t k = 0; k < d; ++k) {
        if (k < pf_n) _mm_prefetch(pf + 64 * k, _MM_HINT_T0);
        const float* t = tile + k * kClassTile512;
        const __m512 t0 = _mm512_loadu_ps(t), t1 = _mm512_loadu_ps(t + 16);
        for (int r = 0; r < R; ++r) {
            const __m512 hv = _mm512_set1_ps(h[r * ld + k]);
            a[r][0] = _mm512_fmadd_ps(hv, t0, a[r][0]);
            a[r][1] = _mm512_fmadd_ps(hv, t1, a[r][1]);
        }
    }
    for (int r = 0; r < R; ++r) {
        _mm512_storeu_ps(acc[r], a[r][0]);
        _mm512_storeu_ps(acc[r] + 16, a[r][1]);
    }
}

}  // namespace

void RowDotsAvx512(const float* h, int64_t rows, int64_t ld, const PackedPrototypes& t, float* out,
                   const void* prefetch, int64_t prefetch_bytes) {
    const int64_t lines = prefetch ? prefetch_bytes / 64 : 0;
    int64_t line = 0;
    RowDotsTiled<kClassTile512, 8>(
        h, rows, ld, t, out, [&](auto r, const float* hr, const float* tile, auto& acc) {
            const int64_t n =
                std::min(t.dim(), lines - line);  // one line of the region per step, in order
            DotsTile512<decltype(r)::value>(hr, ld, tile, t.dim(), acc,
                                            static_cast<const char*>(prefetch) + 64 * line, n);
            line += n;
        });
}

#else

bool HasAvx512() { return false; }

void RowDotsAvx512(const float*, int64_t, int64_t, const PackedPrototypes&, float*, const void*,
                   int64_t) {}

#endif

}  // namespace utto::core::detail

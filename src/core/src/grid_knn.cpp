#include "grid_knn.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

namespace utto::core::detail {
namespace {

constexpr int kKeyBits = 16;  // per dimension: up to 65535 cells along an axis
constexpr uint64_t kKeyMask = (uint64_t{1} << kKeyBits) - 1;
constexpr double kCellQuantile = 0.97;  // share of queries answered from their cell block
constexpr int64_t kSamples = 1024;      // queries sampled to choose the cell size

/// Cells in key order; the points of cell c are sorted[start[c] .. start[c + 1]).
struct Grid {
    int dim = 0;
    double cell = 0.0;
    std::array<double, 4> origin{};
    std::array<int64_t, 4> extent{};
    std::vector<uint64_t> key;
    std::vector<int64_t> start;
    std::vector<int32_t> sorted;

    [[nodiscard]] uint64_t KeyOf(const float* p) const {
        uint64_t key_value = 0;
        for (int d = 0; d < dim; ++d) {
            const auto c = static_cast<uint64_t>(
                std::floor((static_cast<double>(p[d]) - origin[static_cast<size_t>(d)]) / cell));
            key_value |=
                std::min<uint64_t>(c, static_cast<uint64_t>(extent[static_cast<size_t>(d)] - 1))
                << (kKeyBits * d);
        }
        return key_value;
    }
};

/// The cell size: a high quantile of the sampled queries' k-th neighbour distance, so that most
/// queries find all their neighbours within one cell of their own. 0 when the data are degenerate.
double ChooseCellSize(const float* points, int64_t n, int dim, int k, const KdTree& tree) {
    const int64_t samples = std::min(n, kSamples);
    std::vector<float> dk(static_cast<size_t>(samples), 0.0f);
    tbb::parallel_for(int64_t{0}, samples, [&](int64_t s) {
        std::vector<int32_t> idx(static_cast<size_t>(k) + 1);
        std::vector<float> d2(static_cast<size_t>(k) + 1);
        const int64_t i = s * n / samples;
        const int found = tree.Knn(points + i * dim, k + 1, idx.data(), d2.data());
        dk[static_cast<size_t>(s)] = found > 0 ? d2[static_cast<size_t>(found) - 1] : 0.0f;
    });
    const auto q =
        dk.begin() + static_cast<std::ptrdiff_t>(kCellQuantile * static_cast<double>(samples - 1));
    std::nth_element(dk.begin(), q, dk.end());
    return std::sqrt(static_cast<double>(*q));
}

bool BuildGrid(const float* points, int64_t n, int dim, double cell, Grid* g) {
    g->dim = dim;
    std::array<double, 4> lo{}, hi{};
    lo.fill(INFINITY);
    hi.fill(-INFINITY);
    for (int64_t i = 0; i < n; ++i) {
        for (int d = 0; d < dim; ++d) {
            lo[static_cast<size_t>(d)] =
                std::min(lo[static_cast<size_t>(d)], static_cast<double>(points[i * dim + d]));
            hi[static_cast<size_t>(d)] =
                std::max(hi[static_cast<size_t>(d)], static_cast<double>(points[i * dim + d]));
        }
    }
    double widest = 0.0;
    for (int d = 0; d < dim; ++d)
        widest = std::max(widest, hi[static_cast<size_t>(d)] - lo[static_cast<size_t>(d)]);
    if (!std::isfinite(widest)) return false;
    g->cell = std::max(
        cell, widest / static_cast<double>(kKeyMask - 2));  // the key must hold every coordinate
    for (int d = 0; d < dim; ++d) {
        g->origin[static_cast<size_t>(d)] = lo[static_cast<size_t>(d)];
        g->extent[static_cast<size_t>(d)] =
            static_cast<int64_t>((hi[static_cast<size_t>(d)] - lo[static_cast<size_t>(d)]) /
                                 g->cell) +
            1;
    }
    std::vector<std::pair<uint64_t, int32_t>> keyed(static_cast<size_t>(n));
    tbb::parallel_for(int64_t{0}, n, [&](int64_t i) {
        keyed[static_cast<size_t>(i)] = {g->KeyOf(points + i * dim), static_cast<int32_t>(i)};
    });
    tbb::parallel_sort(keyed.begin(), keyed.end());
    g->sorted.resize(static_cast<size_t>(n));
    for (int64_t i = 0; i < n; ++i) {
        g->sorted[static_cast<size_t>(i)] = keyed[static_cast<size_t>(i)].second;
        if (i == 0 ||
            keyed[static_cast<size_t>(i)].first != keyed[static_cast<size_t>(i) - 1].first) {
            g->key.push_back(keyed[static_cast<size_t>(i)].first);
            g->start.push_back(i);
        }
    }
    g->start.push_back(n);
    return true;
}

/// Answers the queries of cells [c0, c1); queries that the block cannot certify get need[i] = 1.
template <int D>
void AnswerCells(const float* points, const Grid& g, int k, int64_t c0, int64_t c1, KnnLists* out,
                 std::vector<uint8_t>* need) {
    const float radius2 = static_cast<float>(g.cell * g.cell);
    std::vector<int32_t> cand;
    std::array<std::vector<float>, D> coord;  // candidates' coordinates, one array per axis
    std::vector<float> d2;
    std::vector<std::pair<float, int32_t>> near;
    // The block of 3^D cells around a cell is 3^(D-1) runs of up to three cells adjacent along axis
    // 0 (the lowest key bits), in key order. Cells come in key order, so each run's first key only
    // grows from cell to cell: a cursor per run finds it by a short forward scan instead of a
    // binary search per block cell (the candidates and their order are the same).
    constexpr int kRuns = D == 2 ? 3 : D == 3 ? 9 : 27;
    std::array<int64_t, kRuns> cursor;
    cursor.fill(-1);
    const auto cells = static_cast<int64_t>(g.key.size());
    for (int64_t c = c0; c < c1; ++c) {
        std::array<int64_t, D> at{};
        for (int d = 0; d < D; ++d)
            at[static_cast<size_t>(d)] =
                static_cast<int64_t>((g.key[static_cast<size_t>(c)] >> (kKeyBits * d)) & kKeyMask);
        cand.clear();
        for (auto& v : coord) v.clear();
        const auto x0 = static_cast<uint64_t>(std::max<int64_t>(at[0] - 1, 0)),
                   x1 = static_cast<uint64_t>(std::min(at[0] + 1, g.extent[0] - 1));
        for (int run = 0; run < kRuns; ++run) {
            uint64_t high = 0;
            bool inside = true;
            for (int d = 1, rest = run; d < D; ++d, rest /= 3) {
                const int64_t v = at[static_cast<size_t>(d)] + rest % 3 - 1;
                inside = inside && v >= 0 && v < g.extent[static_cast<size_t>(d)];
                high |= static_cast<uint64_t>(std::max<int64_t>(v, 0)) << (kKeyBits * d);
            }
            if (!inside) continue;
            const uint64_t lo = high | x0, hi = high | x1;
            int64_t& cur = cursor[static_cast<size_t>(run)];
            if (cur < 0 || (cur + 16 < cells && g.key[static_cast<size_t>(cur) + 16] < lo)) {
                cur = std::lower_bound(g.key.begin() + std::max<int64_t>(cur, 0), g.key.end(), lo) -
                      g.key.begin();
            }
            while (cur < cells && g.key[static_cast<size_t>(cur)] < lo) ++cur;
            for (int64_t nc = cur; nc < cells && g.key[static_cast<size_t>(nc)] <= hi; ++nc) {
                for (int64_t s = g.start[static_cast<size_t>(nc)];
                     s < g.start[static_cast<size_t>(nc) + 1]; ++s) {
                    const int32_t j = g.sorted[static_cast<size_t>(s)];
                    cand.push_back(j);
                    for (int d = 0; d < D; ++d)
                        coord[static_cast<size_t>(d)].push_back(
                            points[static_cast<int64_t>(j) * D + d]);
                }
            }
        }
        const size_t m = cand.size();
        d2.resize(m);
        for (int64_t s = g.start[static_cast<size_t>(c)]; s < g.start[static_cast<size_t>(c) + 1];
             ++s) {
            const int32_t i = g.sorted[static_cast<size_t>(s)];
            const float* q = points + static_cast<int64_t>(i) * D;
            {
                const float q0 = q[0];
                const float* x = coord[0].data();
                for (size_t t = 0; t < m; ++t) d2[t] = (x[t] - q0) * (x[t] - q0);
            }
            for (int d = 1; d < D; ++d) {  // vectorises over the candidates
                const float qd = q[d];
                const float* x = coord[static_cast<size_t>(d)].data();
                for (size_t t = 0; t < m; ++t) d2[t] += (x[t] - qd) * (x[t] - qd);
            }
            // Only points within one cell can be certified; beyond it a closer point may lie
            // outside the block. The filter is branch-free (its outcome is unpredictable).
            near.resize(m);
            size_t kept = 0;
            for (size_t t = 0; t < m; ++t) {
                near[kept] = {d2[t], cand[t]};
                kept += d2[t] <= radius2 && cand[t] != i ? 1 : 0;
            }
            if (kept < static_cast<size_t>(k)) {
                (*need)[static_cast<size_t>(i)] = 1;
                continue;
            }
            // The k smallest (distance, index) pairs, sorted, by insertion into the front of
            // `near`.
            for (size_t t = 1; t < kept; ++t) {
                const std::pair<float, int32_t> item = near[t];
                size_t pos = std::min(t, static_cast<size_t>(k));
                if (pos == static_cast<size_t>(k) && !(item < near[pos - 1])) continue;
                for (; pos > 0 && item < near[pos - 1]; --pos) {
                    if (pos < static_cast<size_t>(k)) near[pos] = near[pos - 1];
                }
                near[pos] = item;
            }
            const size_t base = static_cast<size_t>(i) * static_cast<size_t>(k);
            for (int t = 0; t < k; ++t) {
                out->index[base + static_cast<size_t>(t)] = near[static_cast<size_t>(t)].second;
                out->sqdist[base + static_cast<size_t>(t)] = near[static_cast<size_t>(t)].first;
            }
        }
    }
}

}  // namespace

bool GridKnnSelf(const float* points, int64_t n, int dim, int k, const KdTree& tree,
                 KnnLists* out) {
    if (dim < 2 || dim > 4 || n <= k) return false;
    const double cell = ChooseCellSize(points, n, dim, k, tree);
    Grid g;
    if (!(cell > 0.0) || !BuildGrid(points, n, dim, cell, &g)) return false;
    std::vector<uint8_t> need(static_cast<size_t>(n), 0);
    const auto cells = static_cast<int64_t>(g.key.size());
    tbb::parallel_for(tbb::blocked_range<int64_t>(0, cells, 64),
                      [&](const tbb::blocked_range<int64_t>& r) {
                          switch (dim) {
                              case 2:
                                  AnswerCells<2>(points, g, k, r.begin(), r.end(), out, &need);
                                  break;
                              case 3:
                                  AnswerCells<3>(points, g, k, r.begin(), r.end(), out, &need);
                                  break;
                              default:
                                  AnswerCells<4>(points, g, k, r.begin(), r.end(), out, &need);
                                  break;
                          }
                      });
    // The rest from the tree; distances are recomputed the same way so both paths agree exactly.
    tbb::parallel_for(
        tbb::blocked_range<int64_t>(0, n, 256), [&](const tbb::blocked_range<int64_t>& r) {
            std::vector<int32_t> idx(static_cast<size_t>(k) + 1);
            std::vector<float> d2(static_cast<size_t>(k) + 1);
            std::vector<std::pair<float, int32_t>> dist;
            for (int64_t i = r.begin(); i != r.end(); ++i) {
                if (!need[static_cast<size_t>(i)]) continue;
                const int found = tree.Knn(points + i * dim, k + 1, idx.data(), d2.data());
                dist.clear();
                for (int t = 0; t < found; ++t) {
                    if (idx[static_cast<size_t>(t)] != i)
                        dist.emplace_back(d2[static_cast<size_t>(t)], idx[static_cast<size_t>(t)]);
                }
                std::sort(dist.begin(), dist.end());
                const size_t base = static_cast<size_t>(i) * static_cast<size_t>(k);
                for (size_t t = 0; t < std::min(dist.size(), static_cast<size_t>(k)); ++t) {
                    out->index[base + t] = dist[t].second;
                    out->sqdist[base + t] = dist[t].first;
                }
            }
        });
    return true;
}

}  // namespace utto::core::detail

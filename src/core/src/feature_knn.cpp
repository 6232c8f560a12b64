#include "feature_knn.hpp"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <Eigen/QR>
#include <algorithm>
#include <array>
#include <random>
#include <utility>

#include "utto/core/error.hpp"

namespace utto::core::detail {
namespace {

// Measured on 150k rows of 32-D clustered noise (bench_refine's phi), mean distance of the 10
// found neighbours over the exact ones (single thread): windows of 15 rows (candidates = 3), 4
// orders + all neighbours' lists 1.16; 2 orders + the closer half 1.25 in 0.59 s; with windows of
// 10 rows (the default, candidates = 2) 1.29 in 0.41 s; 1 order 1.41; a k-d tree on 4 principal
// components with 3k candidates re-ranked gave 1.49 in 1.57 s.
constexpr int kOrders = 2;  // space-filling-curve orders whose windows give the first candidates

/// Z-order codes of the rows of `coords` (m x p) quantised over their bounding box.
std::vector<uint64_t> MortonCodes(const MatrixXfR& coords) {
    const int64_t m = coords.rows();
    const int p = static_cast<int>(coords.cols());
    const int bits = 64 / p;
    const Eigen::RowVectorXf lo = coords.colwise().minCoeff(), hi = coords.colwise().maxCoeff();
    const double levels = static_cast<double>((uint64_t{1} << bits) - 1);
    std::vector<uint64_t> code(static_cast<size_t>(m));
    tbb::parallel_for(
        tbb::blocked_range<int64_t>(0, m, 4096), [&](const tbb::blocked_range<int64_t>& r) {
            std::vector<uint64_t> q(static_cast<size_t>(p));
            for (int64_t i = r.begin(); i != r.end(); ++i) {
                for (int d = 0; d < p; ++d) {
                    const double span = static_cast<double>(hi[d]) - lo[d];
                    const double t =
                        span > 0.0 ? (static_cast<double>(coords(i, d)) - lo[d]) / span : 0.0;
                    q[static_cast<size_t>(d)] =
                        static_cast<uint64_t>(std::clamp(t, 0.0, 1.0) * levels);
                }
                uint64_t c = 0;
                for (int b = bits - 1; b >= 0; --b) {
                    for (int d = 0; d < p; ++d)
                        c = (c << 1) | ((q[static_cast<size_t>(d)] >> b) & 1u);
                }
                code[static_cast<size_t>(i)] = c;
            }
        });
    return code;
}

/// Order r >= 1: a fixed random rotation and shift of the coordinates (order 0 uses them as
/// they are).
MatrixXfR Transformed(const MatrixXfR& search, int r) {
    const int p = static_cast<int>(search.cols());
    std::mt19937 rng(1234u + static_cast<uint32_t>(r));
    std::normal_distribution<double> g01;
    Eigen::MatrixXd a(p, p);
    for (int64_t i = 0; i < a.size(); ++i) a.data()[i] = g01(rng);
    const Eigen::MatrixXd q = Eigen::HouseholderQR<Eigen::MatrixXd>(a).householderQ();
    const Eigen::MatrixXf rot = q.cast<float>();
    MatrixXfR out = search * rot;
    const Eigen::RowVectorXf span = out.colwise().maxCoeff() - out.colwise().minCoeff();
    std::uniform_real_distribution<float> u(0.0f, 0.5f);
    for (int d = 0; d < p; ++d) out.col(d).array() += u(rng) * span[d];
    return out;
}

/// |a - b|^2 with eight partial sums (vectorised without reassociating a single sum).
inline float SquaredDistance(const float* a, const float* b, int64_t e) {
    float lane[8] = {0, 0, 0, 0, 0, 0, 0, 0};
    int64_t t = 0;
    for (; t + 8 <= e; t += 8) {
        for (int l = 0; l < 8; ++l) lane[l] += (a[t + l] - b[t + l]) * (a[t + l] - b[t + l]);
    }
    float d2 =
        ((lane[0] + lane[4]) + (lane[1] + lane[5])) + ((lane[2] + lane[6]) + (lane[3] + lane[7]));
    for (; t < e; ++t) d2 += (a[t] - b[t]) * (a[t] - b[t]);
    return d2;
}

/// Keeps the k closest of the candidates of row i in out[i]; `stamp` (one entry per row, private
/// to the thread) drops repeated candidates.
void RankCandidates(const MatrixXfR& x, int64_t i, const std::vector<int32_t>& cand, int k,
                    std::vector<uint32_t>& stamp, std::vector<std::pair<float, int32_t>>& scored,
                    KnnLists* out) {
    scored.clear();
    const auto tag = static_cast<uint32_t>(i) + 1;
    stamp[static_cast<size_t>(i)] = tag;
    const int64_t e = x.cols();
    const float* xi = x.data() + i * e;
    for (int32_t j : cand) {
        if (stamp[static_cast<size_t>(j)] == tag) continue;
        stamp[static_cast<size_t>(j)] = tag;
        const float* xj = x.data() + static_cast<int64_t>(j) * e;
        scored.emplace_back(SquaredDistance(xi, xj, e), j);
    }
    const size_t take = std::min(scored.size(), static_cast<size_t>(k));
    std::partial_sort(scored.begin(), scored.begin() + static_cast<std::ptrdiff_t>(take),
                      scored.end());
    const size_t base = static_cast<size_t>(i) * static_cast<size_t>(k);
    for (size_t t = 0; t < take; ++t) {
        out->index[base + t] = scored[t].second;
        out->sqdist[base + t] = scored[t].first;
    }
}

/// order[pos] = row and rank[row] = pos along the curve of `coords`.
void CurveOrder(const MatrixXfR& coords, std::vector<int32_t>* order, std::vector<int32_t>* rank) {
    const int64_t m = coords.rows();
    const std::vector<uint64_t> code = MortonCodes(coords);
    std::vector<std::pair<uint64_t, int32_t>> keyed(static_cast<size_t>(m));
    for (int64_t i = 0; i < m; ++i)
        keyed[static_cast<size_t>(i)] = {code[static_cast<size_t>(i)], static_cast<int32_t>(i)};
    tbb::parallel_sort(keyed.begin(), keyed.end());
    order->resize(static_cast<size_t>(m));
    rank->resize(static_cast<size_t>(m));
    for (int64_t pos = 0; pos < m; ++pos) {
        (*order)[static_cast<size_t>(pos)] = keyed[static_cast<size_t>(pos)].second;
        (*rank)[static_cast<size_t>(keyed[static_cast<size_t>(pos)].second)] =
            static_cast<int32_t>(pos);
    }
}

/// Round 1 (windows along the orders) and round 2 (neighbours of neighbours) on rows already in
/// the first curve order, so that order 0's windows are contiguous and later rounds mostly local.
KnnLists KnnInCurveOrder(const MatrixXfR& x, const MatrixXfR& search, int k, int window) {
    const int64_t m = x.rows();
    KnnLists out;
    out.num_queries = m;
    out.k = k;
    out.index.assign(static_cast<size_t>(m) * static_cast<size_t>(k), -1);
    out.sqdist.assign(out.index.size(), 0.0f);
    std::vector<std::vector<int32_t>> order(kOrders), rank(kOrders);
    for (int r = 1; r < kOrders; ++r)
        CurveOrder(Transformed(search, r), &order[static_cast<size_t>(r)],
                   &rank[static_cast<size_t>(r)]);
    tbb::enumerable_thread_specific<std::vector<uint32_t>> stamps(
        [m] { return std::vector<uint32_t>(static_cast<size_t>(m), 0u); });
    // Ranks, for every row i, the candidates gather(i, cand) lists. Random reads beyond L2 cost
    // 115-160 ns on the VM of bench/results, so the loop is software-pipelined: touch(i) requests
    // what gather(i) reads kTouchAhead rows ahead, and the candidates' rows (and their stamps)
    // are requested kRowsAhead rows before they are ranked.
    constexpr int64_t kRowsAhead = 2, kTouchAhead = 4;
    auto rank_all = [&](auto&& gather, auto&& touch) {
        tbb::parallel_for(
            tbb::blocked_range<int64_t>(0, m, 512), [&](const tbb::blocked_range<int64_t>& rg) {
                std::array<std::vector<int32_t>, kRowsAhead + 1> ring;
                std::vector<std::pair<float, int32_t>> scored;
                std::vector<uint32_t>& stamp = stamps.local();
                const int64_t e = x.cols();
                auto prepare = [&](int64_t i) {
                    if (i >= rg.end()) return;
                    if (i + kTouchAhead - kRowsAhead < rg.end())
                        touch(i + kTouchAhead - kRowsAhead);
                    std::vector<int32_t>& cand = ring[static_cast<size_t>(i % (kRowsAhead + 1))];
                    cand.clear();
                    gather(i, cand);
                    for (int32_t j : cand) {
                        const float* xj = x.data() + static_cast<int64_t>(j) * e;
                        for (int64_t t = 0; t < e; t += 16) __builtin_prefetch(xj + t);
                        __builtin_prefetch(stamp.data() + j, 1);
                    }
                };
                for (int64_t i = rg.begin();
                     i < std::min(rg.end(), rg.begin() + kTouchAhead - kRowsAhead); ++i)
                    touch(i);
                for (int64_t i = rg.begin(); i < rg.begin() + kRowsAhead; ++i) prepare(i);
                for (int64_t i = rg.begin(); i != rg.end(); ++i) {
                    prepare(i + kRowsAhead);
                    RankCandidates(x, i, ring[static_cast<size_t>(i % (kRowsAhead + 1))], k, stamp,
                                   scored, &out);
                }
            });
    };
    // Positions [a, b] of row i's window along order r.
    auto window_of = [&](int r, int64_t i) {
        const int64_t pos = rank[static_cast<size_t>(r)][static_cast<size_t>(i)];
        return std::pair<int64_t, int64_t>(std::max<int64_t>(0, pos - window),
                                           std::min<int64_t>(m - 1, pos + window));
    };
    rank_all(
        [&](int64_t i, std::vector<int32_t>& cand) {
            for (int64_t t = std::max<int64_t>(0, i - window);
                 t <= std::min<int64_t>(m - 1, i + window); ++t)
                cand.push_back(static_cast<int32_t>(t));
            for (int r = 1; r < kOrders; ++r) {
                const auto [a, b] = window_of(r, i);
                for (int64_t t = a; t <= b; ++t)
                    cand.push_back(order[static_cast<size_t>(r)][static_cast<size_t>(t)]);
            }
        },
        [&](int64_t i) {
            for (int r = 1; r < kOrders; ++r) {
                const auto [a, b] = window_of(r, i);
                for (int64_t t = a; t <= b; t += 16)
                    __builtin_prefetch(order[static_cast<size_t>(r)].data() + t);
            }
        });
    // Stamps are tagged by query row, so round 2 must start from clean arrays.
    for (auto& st : stamps) std::fill(st.begin(), st.end(), 0u);
    const KnnLists first = out;
    const auto ku = static_cast<size_t>(k);
    rank_all(
        [&](int64_t i, std::vector<int32_t>& cand) {
            for (int a = 0; a < (k + 1) / 2;
                 ++a) {  // the lists of the closer half of the neighbours
                const int32_t j = first.index[static_cast<size_t>(i) * ku + static_cast<size_t>(a)];
                if (j < 0) continue;
                cand.push_back(j);
                for (int b = 0; b < k; ++b) {
                    const int32_t jj =
                        first.index[static_cast<size_t>(j) * ku + static_cast<size_t>(b)];
                    if (jj >= 0) cand.push_back(jj);
                }
            }
        },
        [&](int64_t i) {
            for (int a = 0; a < (k + 1) / 2; ++a) {
                const int32_t j = first.index[static_cast<size_t>(i) * ku + static_cast<size_t>(a)];
                if (j >= 0) __builtin_prefetch(first.index.data() + static_cast<size_t>(j) * ku);
            }
        });
    return out;
}

}  // namespace

KnnLists WindowedKnn(const MatrixXfR& x, const MatrixXfR& search, int k, int window) {
    const int64_t m = x.rows();
    if (search.rows() != m || search.cols() < 1 || search.cols() > 8)
        throw Error("WindowedKnn: search coordinates must be m x p, 1 <= p <= 8");
    KnnLists out;
    out.num_queries = m;
    out.k = k;
    out.index.assign(static_cast<size_t>(m) * static_cast<size_t>(k), -1);
    out.sqdist.assign(out.index.size(), 0.0f);
    if (m < 2 || k < 1) return out;
    std::vector<int32_t> order, rank;
    CurveOrder(search, &order, &rank);
    MatrixXfR xs(m, x.cols()), ss(m, search.cols());
    tbb::parallel_for(int64_t{0}, m, [&](int64_t pos) {
        xs.row(pos) = x.row(order[static_cast<size_t>(pos)]);
        ss.row(pos) = search.row(order[static_cast<size_t>(pos)]);
    });
    const KnnLists sorted = KnnInCurveOrder(xs, ss, k, window);
    tbb::parallel_for(int64_t{0}, m, [&](int64_t pos) {
        const size_t src = static_cast<size_t>(pos) * static_cast<size_t>(k);
        const size_t dst =
            static_cast<size_t>(order[static_cast<size_t>(pos)]) * static_cast<size_t>(k);
        for (int t = 0; t < k; ++t) {
            const int32_t j = sorted.index[src + static_cast<size_t>(t)];
            out.index[dst + static_cast<size_t>(t)] = j >= 0 ? order[static_cast<size_t>(j)] : -1;
            out.sqdist[dst + static_cast<size_t>(t)] = sorted.sqdist[src + static_cast<size_t>(t)];
        }
    });
    return out;
}

}  // namespace utto::core::detail

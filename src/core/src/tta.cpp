#include "utto/core/tta.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>
#include <tbb/partitioner.h>

#include <nlohmann/json.hpp>

#if defined(__SSE2__)
#include <immintrin.h>
#endif

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>

#include "row_dots.hpp"
#include "utto/core/error.hpp"
#include "utto/core/memory.hpp"

namespace utto::core {
namespace {

constexpr int64_t kRows = 32;  // rows per block: a block of every view stays in cache

using BlockColumn = Eigen::Matrix<float, Eigen::Dynamic, 1, 0, kRows, 1>;  // on the stack

/// In place, for a block of at most kRows rows: each row <- softmax(row), using the row's max for
/// stability. Whole-block array expressions, so that exp runs vectorised over all rows at once.
template <typename Block>
void SoftmaxRows(Block&& z) {
    const BlockColumn mx = z.rowwise().maxCoeff();
    z.colwise() -= mx;
    z.array() = z.array().exp();
    const BlockColumn sum = z.rowwise().sum();
    z.array().colwise() /= sum.array();
}

/// In place: logits tau * dots / |h| for a block of at most kRows rows and its embeddings h;
/// zero-norm rows give zero logits.
template <typename Dots, typename Rows>
void ToLogits(Dots&& dots, const Rows& h, float tau) {
    BlockColumn scale = h.rowwise().norm();
    for (Eigen::Index i = 0; i < scale.size(); ++i)
        scale[i] = scale[i] > 0.0f ? tau / scale[i] : 0.0f;
    dots.array().colwise() *= scale.array();
}

float Entropy(const float* p, int64_t c) {
    double h = 0.0;
    for (int64_t k = 0; k < c; ++k) {
        if (p[k] > 0.0f) h -= static_cast<double>(p[k]) * std::log(static_cast<double>(p[k]));
    }
    return static_cast<float>(h);
}

/// dst = src for `count` floats with non-temporal stores where dst is aligned (32 bytes with AVX,
/// 16 with SSE2; a plain copy elsewhere): H-bar is written once and read back only after the
/// whole pass, so the stores need not fetch the lines first (a read of 460 MB at 150k x 768) nor
/// evict the views' blocks from the caches.
void StreamCopy(const float* src, float* dst, int64_t count) {
#if defined(__AVX__)
    constexpr int64_t kLanes = 8;
#elif defined(__SSE2__)
    constexpr int64_t kLanes = 4;
#else
    constexpr int64_t kLanes = 1;
#endif
    constexpr uintptr_t kMask = kLanes * sizeof(float) - 1;
    int64_t i = 0;
    while (i < count && (reinterpret_cast<uintptr_t>(dst + i) & kMask) != 0) {
        dst[i] = src[i];
        ++i;
    }
#if defined(__AVX__)
    for (; i + kLanes <= count; i += kLanes) _mm256_stream_ps(dst + i, _mm256_loadu_ps(src + i));
#elif defined(__SSE2__)
    for (; i + kLanes <= count; i += kLanes) _mm_stream_ps(dst + i, _mm_loadu_ps(src + i));
#endif
    for (; i < count; ++i) dst[i] = src[i];
}

/// Makes the streamed stores of this thread visible before the pass is joined.
void StreamFence() {
#if defined(__SSE2__)
    _mm_sfence();
#endif
}

}  // namespace

void TtaOptions::Validate() const {
    if (!(tau > 0.0)) throw ConfigError("tta.tau = " + std::to_string(tau) + ": must be > 0");
}

nlohmann::json TtaOptions::ToJson() const {
    return {{"tau", tau}, {"reliability", ToString(reliability)}};
}

MatrixXfR CosineSoftmax(const MatrixXfR& h, const MatrixXfR& prototypes, double tau) {
    if (h.cols() != prototypes.cols())
        throw Error("CosineSoftmax: embedding and prototype dimensions differ");
    const int64_t n = h.rows(), c = prototypes.rows();
    const detail::PackedPrototypes packed(prototypes);
    MatrixXfR out(n, c);
    tbb::parallel_for(int64_t{0}, (n + kRows - 1) / kRows, [&](int64_t blk) {
        const int64_t r0 = blk * kRows, rows = std::min(kRows, n - r0);
        const auto hb = h.middleRows(r0, rows);
        MatrixXfR z(rows, c);
        detail::RowDots(h.data() + r0 * h.cols(), rows, h.cols(), packed, z.data());
        ToLogits(z, hb, static_cast<float>(tau));
        SoftmaxRows(z);
        out.middleRows(r0, rows) = z;
    });
    return out;
}

namespace {

void CheckViews(std::span<const FeatureView> views, const MatrixXfR& prototypes) {
    if (views.empty()) throw Error("AggregateViews: no views");
    const int64_t n = views[0].rows, d = views[0].cols;
    if (prototypes.cols() != d) {
        throw Error("embeddings have d = " + std::to_string(d) +
                    " but the text prototypes have d = " + std::to_string(prototypes.cols()));
    }
    for (const FeatureView& v : views) {
        if (v.rows != n || v.cols != d) throw Error("AggregateViews: views differ in shape");
        if (v.row_index != nullptr)
            throw Error("AggregateViews: indexed views are aggregated by TtaAccumulator");
    }
}

/// Everything one block of rows needs, shared by all blocks.
struct Aggregation {
    std::span<const FeatureView> views;
    const detail::PackedPrototypes* packed = nullptr;
    const TtaOptions* options = nullptr;
    const WeightOptions* weight = nullptr;  ///< with evidence: w_v = weight(rho_v)
    TtaResult* out = nullptr;
    double evidence_min_reliability = 0.0;  ///< V_c keeps the vertices with rho_v >= this
};

using ArgmaxMatrix = Eigen::Matrix<int32_t, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// One view's contribution to rows [r0, r0 + rows): the sums of its dots (dsum), embeddings
/// (hsum) and softmax (pbar), its argmax per row (column v of argmax) and, for mutual information,
/// its entropies. Every update is element by element, so the sums do not depend on how the rows are
/// stored. `next` (`next_bytes`) is prefetched meanwhile.
template <typename Hsum, typename Sums, typename Argmax, typename Entropies>
void AddViewRows(const Aggregation& a, const float* hp, int64_t rows, int64_t v, const float* next,
                 int64_t next_bytes, Hsum&& hsum, Sums&& dsum, Sums&& pbar, MatrixXfR& z,
                 Argmax&& argmax, Entropies&& view_entropy) {
    const int64_t d = a.packed->dim(), c = a.packed->classes();
    const float tau = static_cast<float>(a.options->tau);
    const bool need_entropy = a.options->reliability == ReliabilityMode::kMutualInformation;
    const Eigen::Map<const MatrixXfR> hb(hp, rows, d);
    detail::RowDots(hp, rows, d, *a.packed, z.data(), next, next_bytes);
    dsum += z;
    hsum += hb;
    ToLogits(z, hb, tau);
    SoftmaxRows(z);
    for (int64_t i = 0; i < rows; ++i) {
        Eigen::Index best = 0;
        z.row(i).maxCoeff(&best);
        argmax(i, v) = static_cast<int32_t>(best);
        if (need_entropy) view_entropy[i] += Entropy(z.row(i).data(), c);
    }
    pbar += z;
}

/// Rows [r0, r0 + rows) after all m views: H-bar (hsum, scaled in place), the unary, reliability
/// and agreement into *a.out; evidence (if any) gains the block's w_v h-bar_v per argmax class.
void FinishRows(const Aggregation& a, int64_t r0, int64_t rows, int64_t m,
                Eigen::Ref<MatrixXfR> hsum, MatrixXfR& dsum, MatrixXfR& pbar,
                const ArgmaxMatrix& argmax, const Eigen::VectorXf& view_entropy,
                ClassEvidence* evidence) {
    const int64_t c = a.packed->classes();
    const float tau = static_cast<float>(a.options->tau);
    const double log_c = c > 1 ? std::log(static_cast<double>(c)) : 1.0;
    const float inv_m = 1.0f / static_cast<float>(m);
    hsum *= inv_m;
    dsum *= inv_m;
    pbar *= inv_m;
    ToLogits(dsum, hsum, tau);  // H-bar . t_c is the mean of the views' dots
    SoftmaxRows(dsum);
    TtaResult& out = *a.out;
    for (int64_t i = 0; i < rows; ++i) {
        Eigen::Index best = 0;
        const float p_best = pbar.row(i).maxCoeff(&best);
        int agree = 0;
        for (int64_t v = 0; v < m; ++v) agree += argmax(i, v) == best ? 1 : 0;
        const float frac = static_cast<float>(agree) * inv_m;
        float rho = 0.0f;
        switch (a.options->reliability) {
            case ReliabilityMode::kAgreement:
                rho = frac * p_best;
                break;
            case ReliabilityMode::kEntropy:
                rho =
                    c > 1 ? static_cast<float>(1.0 - Entropy(pbar.row(i).data(), c) / log_c) : 1.0f;
                break;
            case ReliabilityMode::kMutualInformation: {
                const double mi = Entropy(pbar.row(i).data(), c) - view_entropy[i] * inv_m;
                rho = c > 1 ? static_cast<float>(1.0 - mi / log_c) : 1.0f;
                break;
            }
        }
        rho = std::clamp(rho, 0.0f, 1.0f);
        out.reliability[static_cast<size_t>(r0 + i)] = rho;
        out.view_agreement[static_cast<size_t>(r0 + i)] = frac;
        if (evidence) {
            Eigen::Index cls = 0;
            dsum.row(i).maxCoeff(&cls);
            const auto w = static_cast<double>(static_cast<float>((*a.weight)(rho)));
            evidence->all_weight[static_cast<size_t>(cls)] += w;
            if (rho >= a.evidence_min_reliability) {
                evidence->sums.row(cls) += w * hsum.row(i).cast<double>();
                evidence->weight[static_cast<size_t>(cls)] += w;
                ++evidence->count[static_cast<size_t>(cls)];
            }
        }
    }
    out.unary.middleRows(r0, rows) = dsum;
}

/// Rows [r0, r0 + rows) of every view at once (the views all in memory): hsum (rows x d) receives
/// H-bar of the block.
void AggregateBlock(const Aggregation& a, int64_t r0, int64_t rows, Eigen::Ref<MatrixXfR> hsum,
                    ClassEvidence* evidence) {
    const int64_t d = a.views[0].cols, c = a.packed->classes();
    const auto m = static_cast<int64_t>(a.views.size());
    hsum.setZero();
    MatrixXfR dsum = MatrixXfR::Zero(rows, c), pbar = MatrixXfR::Zero(rows, c), z(rows, c);
    ArgmaxMatrix argmax(rows, m);
    Eigen::VectorXf view_entropy = Eigen::VectorXf::Zero(rows);
    for (int64_t v = 0; v < m; ++v) {
        const float* hp = a.views[static_cast<size_t>(v)].data + r0 * d;
        // Meanwhile fetch the next view's rows; after the last view, the next block's of view 0.
        const int64_t next_r0 = v + 1 < m ? r0 : r0 + rows;
        const int64_t next_rows = std::clamp<int64_t>(a.views[0].rows - next_r0, 0, rows);
        const float* next = a.views[static_cast<size_t>(v + 1 < m ? v + 1 : 0)].data + next_r0 * d;
        AddViewRows(a, hp, rows, v, next, next_rows * d * static_cast<int64_t>(sizeof(float)), hsum,
                    dsum, pbar, z, argmax, view_entropy);
    }
    FinishRows(a, r0, rows, m, hsum, dsum, pbar, argmax, view_entropy, evidence);
}

TtaResult NewResult(int64_t n, int64_t c) {
    TtaResult out;
    out.unary.resize(n, c);
    out.reliability.assign(static_cast<size_t>(n), 0.0f);
    out.view_agreement.assign(static_cast<size_t>(n), 0.0f);
    return out;
}

/// Zero evidence for c classes of dimension d (0 x 0 when none is wanted: nothing to sum or copy).
ClassEvidence ZeroEvidence(int64_t c, int64_t d) {
    ClassEvidence e;
    e.sums = Eigen::MatrixXd::Zero(c, d);
    e.weight.assign(static_cast<size_t>(c), 0.0);
    e.count.assign(static_cast<size_t>(c), 0);
    e.all_weight.assign(static_cast<size_t>(c), 0.0);
    return e;
}

constexpr int64_t kChunkBlocks = 32;  // blocks per reduction leaf: a fixed tree of sums

/// Runs block(r0, rows, hsum, evidence) over every block of kRows rows, with a kRows x d scratch
/// for H-bar, in parallel; the class evidence (if wanted) is summed over fixed chunks of blocks
/// combined in a fixed tree, so sums do not depend on the thread count.
template <typename BlockFn>
ClassEvidence ForEachBlock(int64_t n, int64_t c, int64_t d, bool with_evidence, BlockFn&& block) {
    const int64_t blocks = (n + kRows - 1) / kRows;
    return tbb::parallel_deterministic_reduce(
        tbb::blocked_range<int64_t>(0, blocks, kChunkBlocks),
        with_evidence ? ZeroEvidence(c, d) : ZeroEvidence(0, 0),
        [&](const tbb::blocked_range<int64_t>& r, ClassEvidence acc) {
            MatrixXfR hsum(kRows, d);
            for (int64_t blk = r.begin(); blk != r.end(); ++blk) {
                const int64_t r0 = blk * kRows, rows = std::min(kRows, n - r0);
                block(r0, rows, hsum.topRows(rows), with_evidence ? &acc : nullptr);
            }
            StreamFence();
            return acc;
        },
        [](ClassEvidence x, const ClassEvidence& y) {
            x.sums += y.sums;
            for (size_t k = 0; k < x.weight.size(); ++k) {
                x.weight[k] += y.weight[k];
                x.count[k] += y.count[k];
                x.all_weight[k] += y.all_weight[k];
            }
            return x;
        },
        tbb::simple_partitioner());
}

/// Both entry points: H-bar is written to out.mean_embedding when `keep_mean`, else only to the
/// per-chunk scratch; with `evidence`, the class evidence (w_v = (*weight)(rho_v)).
TtaResult Aggregate(std::span<const FeatureView> views, const MatrixXfR& prototypes,
                    const TtaOptions& options, const WeightOptions* weight, ClassEvidence* evidence,
                    bool keep_mean, double evidence_min_reliability) {
    options.Validate();
    if (weight) weight->Validate();
    CheckViews(views, prototypes);
    const int64_t n = views[0].rows, d = views[0].cols, c = prototypes.rows();
    const detail::PackedPrototypes packed(prototypes);
    TtaResult out = NewResult(n, c);
    if (keep_mean) {
        out.mean_embedding.resize(n, d);
        AdviseHugePages(out.mean_embedding);
    }
    const Aggregation a{views, &packed, &options, weight, &out, evidence_min_reliability};
    ClassEvidence total =
        ForEachBlock(n, c, d, evidence != nullptr,
                     [&](int64_t r0, int64_t rows, Eigen::Ref<MatrixXfR> hsum, ClassEvidence* acc) {
                         AggregateBlock(a, r0, rows, hsum, acc);
                         if (keep_mean)
                             StreamCopy(hsum.data(), out.mean_embedding.data() + r0 * d, rows * d);
                     });
    if (evidence) *evidence = std::move(total);
    return out;
}

}  // namespace

TtaResult AggregateViews(std::span<const FeatureView> views, const MatrixXfR& prototypes,
                         const TtaOptions& options) {
    return Aggregate(views, prototypes, options, nullptr, nullptr, true, 0.0);
}

TtaResult AggregateViewsWithEvidence(std::span<const FeatureView> views,
                                     const MatrixXfR& prototypes, const TtaOptions& options,
                                     const WeightOptions& weight, ClassEvidence* evidence,
                                     double evidence_min_reliability) {
    return Aggregate(views, prototypes, options, &weight, evidence, evidence != nullptr,
                     evidence_min_reliability);
}

struct TtaAccumulator::State {
    detail::PackedPrototypes packed;
    TtaOptions options;
    int64_t n = 0, d = 0, c = 0, m = 0, added = 0;
    double seconds = 0.0;
    MatrixXfR hsum, dsum, pbar;  ///< running sums: V x d, V x C, V x C
    ArgmaxMatrix argmax;         ///< V x M
    Eigen::VectorXf entropy;     ///< V (mutual information only)
    explicit State(const MatrixXfR& prototypes) : packed(prototypes) {}
};

TtaAccumulator::TtaAccumulator(int64_t rows, int views, const MatrixXfR& prototypes,
                               const TtaOptions& options)
    : s_(std::make_unique<State>(prototypes)) {
    options.Validate();
    if (rows < 1 || views < 1)
        throw Error("TtaAccumulator: " + std::to_string(rows) + " rows and " +
                    std::to_string(views) + " views (expected at least one of each)");
    State& s = *s_;
    s.options = options;
    s.n = rows;
    s.d = prototypes.cols();
    s.c = prototypes.rows();
    s.m = views;
    s.hsum = MatrixXfR::Zero(s.n, s.d);
    AdviseHugePages(s.hsum);
    s.dsum = MatrixXfR::Zero(s.n, s.c);
    s.pbar = MatrixXfR::Zero(s.n, s.c);
    s.argmax.resize(s.n, s.m);
    s.entropy =
        Eigen::VectorXf::Zero(options.reliability == ReliabilityMode::kMutualInformation ? s.n : 0);
}

TtaAccumulator::~TtaAccumulator() = default;

int TtaAccumulator::added() const { return static_cast<int>(s_->added); }

double TtaAccumulator::seconds() const { return s_->seconds; }

void TtaAccumulator::Add(const FeatureView& view) {
    State& s = *s_;
    if (s.added >= s.m)
        throw Error("TtaAccumulator: all " + std::to_string(s.m) + " views were already added");
    if (view.rows != s.n || view.cols != s.d) {
        throw Error("TtaAccumulator: view " + std::to_string(s.added) + " is " +
                    std::to_string(view.rows) + " x " + std::to_string(view.cols) + ", expected " +
                    std::to_string(s.n) + " x " + std::to_string(s.d));
    }
    if (view.row_index != nullptr) {
        for (int64_t i = 0; i < s.n; ++i) {
            if (view.row_index[i] < 0 || view.row_index[i] >= view.table_rows) {
                throw Error("TtaAccumulator: view " + std::to_string(s.added) + " maps vertex " +
                            std::to_string(i) + " to row " + std::to_string(view.row_index[i]) +
                            " of a table of " + std::to_string(view.table_rows));
            }
        }
    }
    const auto start = std::chrono::steady_clock::now();
    const Aggregation a{{}, &s.packed, &s.options, nullptr, nullptr, 0.0};
    const int64_t v = s.added, d = s.d;
    const int64_t blocks = (s.n + kRows - 1) / kRows;
    tbb::parallel_for(
        tbb::blocked_range<int64_t>(0, blocks, 16), [&](const tbb::blocked_range<int64_t>& r) {
            MatrixXfR z(kRows, s.c), gathered(view.row_index != nullptr ? kRows : 0, d);
            for (int64_t blk = r.begin(); blk != r.end(); ++blk) {
                const int64_t r0 = blk * kRows, rows = std::min(kRows, s.n - r0);
                if (z.rows() != rows) z.resize(rows, s.c);
                const float* hp = view.data + r0 * d;
                int64_t next_rows = std::clamp<int64_t>(s.n - r0 - rows, 0, rows);
                if (view.row_index != nullptr) {  // the block's rows gathered from the table
                    for (int64_t i = 0; i < rows; ++i) {
                        std::copy_n(view.data + static_cast<int64_t>(view.row_index[r0 + i]) * d, d,
                                    gathered.data() + i * d);
                    }
                    hp = gathered.data();
                    next_rows = 0;
                }
                AddViewRows(
                    a, hp, rows, v, hp + rows * d,
                    next_rows * d * static_cast<int64_t>(sizeof(float)),
                    s.hsum.middleRows(r0, rows), s.dsum.middleRows(r0, rows),
                    s.pbar.middleRows(r0, rows), z, s.argmax.middleRows(r0, rows),
                    s.entropy.size() > 0 ? s.entropy.segment(r0, rows) : s.entropy.segment(0, 0));
            }
        });
    ++s.added;
    s.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

TtaResult TtaAccumulator::Finish(const WeightOptions& weight, ClassEvidence* evidence,
                                 double evidence_min_reliability) {
    State& s = *s_;
    if (s.added != s.m)
        throw Error("TtaAccumulator: " + std::to_string(s.added) + " of " + std::to_string(s.m) +
                    " views added");
    weight.Validate();
    const bool keep_mean = evidence != nullptr;
    TtaResult out = NewResult(s.n, s.c);
    const Aggregation a{{}, &s.packed, &s.options, &weight, &out, evidence_min_reliability};
    const Eigen::VectorXf no_entropy = Eigen::VectorXf::Zero(kRows);
    ClassEvidence total = ForEachBlock(
        s.n, s.c, s.d, keep_mean,
        [&](int64_t r0, int64_t rows, Eigen::Ref<MatrixXfR> hsum, ClassEvidence* acc) {
            // The block's sums copied into the same storage as AggregateBlock's, so that the
            // reductions below run exactly as they do there.
            hsum = s.hsum.middleRows(r0, rows);
            MatrixXfR dsum = s.dsum.middleRows(r0, rows), pbar = s.pbar.middleRows(r0, rows);
            const ArgmaxMatrix argmax = s.argmax.middleRows(r0, rows);
            const Eigen::VectorXf entropy = s.entropy.size() > 0
                                                ? Eigen::VectorXf(s.entropy.segment(r0, rows))
                                                : Eigen::VectorXf(no_entropy.head(rows));
            FinishRows(a, r0, rows, s.m, hsum, dsum, pbar, argmax, entropy, acc);
            if (keep_mean) s.hsum.middleRows(r0, rows) = hsum;  // H-bar, in place of its sum
        });
    if (evidence) *evidence = std::move(total);
    if (keep_mean) out.mean_embedding = std::move(s.hsum);
    s.hsum = MatrixXfR();
    s.dsum = MatrixXfR();
    s.pbar = MatrixXfR();
    s.argmax = ArgmaxMatrix();
    return out;
}

}  // namespace utto::core

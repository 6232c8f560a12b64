#include "utto/core/tta.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "utto/core/error.hpp"
#include "utto/core/memory.hpp"
#include "row_dots.hpp"

namespace utto {
namespace {

constexpr int64_t kRows = 32;  // rows per block: a block of every view stays in cache

/// In place: row <- softmax(row), using the max for stability.
template <typename Row>
void SoftmaxInPlace(Row&& row) {
    const float mx = row.maxCoeff();
    row = (row.array() - mx).exp();
    row /= row.sum();
}

/// Logits tau * dots / |h| for one block; zero-norm rows give zero logits.
template <typename Dots, typename Norms>
void ToLogits(Dots& dots, const Norms& norms, float tau) {
    for (Eigen::Index i = 0; i < dots.rows(); ++i) {
        const float n = norms[i];
        dots.row(i) *= n > 0.0f ? tau / n : 0.0f;
    }
}

float Entropy(const float* p, int64_t c) {
    double h = 0.0;
    for (int64_t k = 0; k < c; ++k) {
        if (p[k] > 0.0f) h -= static_cast<double>(p[k]) * std::log(static_cast<double>(p[k]));
    }
    return static_cast<float>(h);
}

}  // namespace

void TtaOptions::Validate() const {
    if (!(tau > 0.0)) throw ConfigError("tta.tau = " + std::to_string(tau) + ": must be > 0");
}

MatrixXfR CosineSoftmax(const MatrixXfR& h, const MatrixXfR& prototypes, double tau) {
    if (h.cols() != prototypes.cols()) throw Error("CosineSoftmax: embedding and prototype dimensions differ");
    const int64_t n = h.rows(), c = prototypes.rows();
    const detail::PackedPrototypes packed(prototypes);
    MatrixXfR out(n, c);
    tbb::parallel_for(int64_t{0}, (n + kRows - 1) / kRows, [&](int64_t blk) {
        const int64_t r0 = blk * kRows, rows = std::min(kRows, n - r0);
        const auto hb = h.middleRows(r0, rows);
        MatrixXfR z(rows, c);
        detail::RowDots(h.data() + r0 * h.cols(), rows, h.cols(), packed, z.data());
        ToLogits(z, hb.rowwise().norm(), static_cast<float>(tau));
        for (int64_t i = 0; i < rows; ++i) SoftmaxInPlace(z.row(i));
        out.middleRows(r0, rows) = z;
    });
    return out;
}

TtaResult AggregateViews(std::span<const FeatureView> views, const MatrixXfR& prototypes, const TtaOptions& options) {
    options.Validate();
    if (views.empty()) throw Error("AggregateViews: no views");
    const int64_t n = views[0].rows, d = views[0].cols, c = prototypes.rows();
    const auto m = static_cast<int64_t>(views.size());
    if (prototypes.cols() != d) {
        throw Error("embeddings have d = " + std::to_string(d) + " but the text prototypes have d = " +
                    std::to_string(prototypes.cols()));
    }
    for (const FeatureView& v : views) {
        if (v.rows != n || v.cols != d) throw Error("AggregateViews: views differ in shape");
    }
    const float tau = static_cast<float>(options.tau);
    const double log_c = c > 1 ? std::log(static_cast<double>(c)) : 1.0;
    const detail::PackedPrototypes packed(prototypes);
    const bool need_entropy = options.reliability == ReliabilityMode::kMutualInformation;

    TtaResult out;
    out.mean_embedding.resize(n, d);
    AdviseHugePages(out.mean_embedding);
    out.unary.resize(n, c);
    out.reliability.assign(static_cast<size_t>(n), 0.0f);
    out.view_agreement.assign(static_cast<size_t>(n), 0.0f);

    tbb::parallel_for(int64_t{0}, (n + kRows - 1) / kRows, [&](int64_t blk) {
        const int64_t r0 = blk * kRows, rows = std::min(kRows, n - r0);
        auto hsum = out.mean_embedding.middleRows(r0, rows);
        hsum.setZero();
        MatrixXfR dsum = MatrixXfR::Zero(rows, c), pbar = MatrixXfR::Zero(rows, c), z(rows, c);
        Eigen::Matrix<int32_t, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> argmax(rows, m);
        Eigen::VectorXf view_entropy = Eigen::VectorXf::Zero(rows);
        for (int64_t v = 0; v < m; ++v) {
            const float* hp = views[static_cast<size_t>(v)].data + r0 * d;
            const Eigen::Map<const MatrixXfR> hb(hp, rows, d);
            detail::RowDots(hp, rows, d, packed, z.data());
            dsum += z;
            hsum += hb;
            ToLogits(z, hb.rowwise().norm(), tau);
            for (int64_t i = 0; i < rows; ++i) {
                SoftmaxInPlace(z.row(i));
                Eigen::Index best = 0;
                z.row(i).maxCoeff(&best);
                argmax(i, v) = static_cast<int32_t>(best);
                if (need_entropy) view_entropy[i] += Entropy(z.row(i).data(), c);
            }
            pbar += z;
        }
        const float inv_m = 1.0f / static_cast<float>(m);
        hsum *= inv_m;
        dsum *= inv_m;
        pbar *= inv_m;
        ToLogits(dsum, hsum.rowwise().norm(), tau);  // H-bar . t_c is the mean of the views' dots
        for (int64_t i = 0; i < rows; ++i) {
            SoftmaxInPlace(dsum.row(i));
            Eigen::Index best = 0;
            const float p_best = pbar.row(i).maxCoeff(&best);
            int agree = 0;
            for (int64_t v = 0; v < m; ++v) agree += argmax(i, v) == best ? 1 : 0;
            const float frac = static_cast<float>(agree) * inv_m;
            float rho = 0.0f;
            switch (options.reliability) {
                case ReliabilityMode::kAgreement: rho = frac * p_best; break;
                case ReliabilityMode::kEntropy:
                    rho = c > 1 ? static_cast<float>(1.0 - Entropy(pbar.row(i).data(), c) / log_c) : 1.0f;
                    break;
                case ReliabilityMode::kMutualInformation: {
                    const double mi = Entropy(pbar.row(i).data(), c) - view_entropy[i] * inv_m;
                    rho = c > 1 ? static_cast<float>(1.0 - mi / log_c) : 1.0f;
                    break;
                }
            }
            out.reliability[static_cast<size_t>(r0 + i)] = std::clamp(rho, 0.0f, 1.0f);
            out.view_agreement[static_cast<size_t>(r0 + i)] = frac;
        }
        out.unary.middleRows(r0, rows) = dsum;
    });
    return out;
}

}  // namespace utto

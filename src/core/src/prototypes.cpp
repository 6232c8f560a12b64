#include "utto/core/prototypes.hpp"

#include <tbb/parallel_for.h>

#include <string>

#include "utto/core/error.hpp"

namespace utto::core {

MatrixXfR PromptEnsemble(const float* embeddings, int64_t classes, int64_t templates, int64_t dim) {
    MatrixXfR t(classes, dim);
    for (int64_t c = 0; c < classes; ++c) {
        Eigen::VectorXd acc = Eigen::VectorXd::Zero(dim);
        for (int64_t k = 0; k < templates; ++k) {
            const Eigen::Map<const Eigen::VectorXf> g(embeddings + (c * templates + k) * dim, dim);
            const double len = g.cast<double>().norm();
            if (!(len > 0.0) || !std::isfinite(len)) {
                throw Error("text embedding of class " + std::to_string(c) + ", template " +
                            std::to_string(k) + " has zero or non-finite norm");
            }
            acc += g.cast<double>() / len;
        }
        acc /= static_cast<double>(templates);
        const double len = acc.norm();
        if (!(len > 0.0))
            throw Error("prompt ensemble of class " + std::to_string(c) + " averages to zero");
        t.row(c) = (acc / len).cast<float>().transpose();
    }
    return t;
}

SceneAdaptiveResult SceneAdaptivePrototypes(const MatrixXfR& h, const MatrixXfR& unary,
                                            const std::vector<float>& w, const MatrixXfR& t,
                                            double eta) {
    if (!(eta >= 0.0 && eta <= 1.0))
        throw ConfigError("eta = " + std::to_string(eta) + ": must be in [0, 1]");
    const int64_t n = h.rows(), d = h.cols(), c = t.rows();
    constexpr int64_t kBlock = 8192;
    const int64_t blocks = (n + kBlock - 1) / kBlock;
    // Per-block partial sums, combined in block order so the result does not depend on threads.
    std::vector<Eigen::MatrixXd> sums(static_cast<size_t>(blocks));
    std::vector<Eigen::VectorXd> wsum(static_cast<size_t>(blocks));
    std::vector<std::vector<int64_t>> cnt(static_cast<size_t>(blocks));
    tbb::parallel_for(int64_t{0}, blocks, [&](int64_t b) {
        Eigen::MatrixXd s = Eigen::MatrixXd::Zero(d, c);
        Eigen::VectorXd ws = Eigen::VectorXd::Zero(c);
        std::vector<int64_t> k(static_cast<size_t>(c), 0);
        for (int64_t v = b * kBlock; v < std::min(n, (b + 1) * kBlock); ++v) {
            Eigen::Index best = 0;
            unary.row(v).maxCoeff(&best);
            const double wv = w[static_cast<size_t>(v)];
            s.col(best) += wv * h.row(v).cast<double>().transpose();
            ws[best] += wv;
            ++k[static_cast<size_t>(best)];
        }
        sums[static_cast<size_t>(b)] = std::move(s);
        wsum[static_cast<size_t>(b)] = std::move(ws);
        cnt[static_cast<size_t>(b)] = std::move(k);
    });
    ClassEvidence ev;
    ev.sums = Eigen::MatrixXd::Zero(c, d);
    ev.weight.assign(static_cast<size_t>(c), 0.0);
    ev.count.assign(static_cast<size_t>(c), 0);
    for (int64_t b = 0; b < blocks; ++b) {
        ev.sums += sums[static_cast<size_t>(b)].transpose();
        for (int64_t k = 0; k < c; ++k) {
            ev.count[static_cast<size_t>(k)] += cnt[static_cast<size_t>(b)][static_cast<size_t>(k)];
            ev.weight[static_cast<size_t>(k)] += wsum[static_cast<size_t>(b)][k];
        }
    }
    return AdaptPrototypes(ev, t, eta);
}

SceneAdaptiveResult AdaptPrototypes(const ClassEvidence& ev, const MatrixXfR& t, double eta) {
    if (!(eta >= 0.0 && eta <= 1.0))
        throw ConfigError("eta = " + std::to_string(eta) + ": must be in [0, 1]");
    const int64_t c = t.rows(), d = t.cols();
    if (ev.sums.rows() != c || ev.sums.cols() != d)
        throw Error("AdaptPrototypes: evidence and prototypes differ in shape");
    SceneAdaptiveResult out;
    out.prototypes.resize(c, d);
    out.support = ev.count;
    out.support_weight = ev.weight;
    for (int64_t k = 0; k < c; ++k) {
        const Eigen::VectorXd tc = t.row(k).cast<double>().transpose();
        Eigen::VectorXd mu = tc;
        const double len = ev.sums.row(k).norm();
        if (out.support[static_cast<size_t>(k)] > 0 &&
            out.support_weight[static_cast<size_t>(k)] > 0.0 && len > 0.0) {
            mu = ev.sums.row(k).transpose() /
                 len;  // dividing by sum w_v first does not change the direction
        }
        Eigen::VectorXd mixed = (1.0 - eta) * tc + eta * mu;
        const double mlen = mixed.norm();
        out.prototypes.row(k) = (mlen > 0.0 ? mixed / mlen : tc).cast<float>().transpose();
    }
    return out;
}

}  // namespace utto::core

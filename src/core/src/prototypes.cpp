#include "utto/core/prototypes.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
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

void AdaptOptions::Validate() const {
    if (!(eta >= 0.0 && eta <= 1.0))
        throw ConfigError("eta = " + std::to_string(eta) + ": must be in [0, 1]");
    if (!(min_reliability >= 0.0 && min_reliability <= 1.0)) {
        throw ConfigError("prototype min_reliability = " + std::to_string(min_reliability) +
                          ": must be in [0, 1]");
    }
}

ClassEvidence SumEvidence(const MatrixXfR& h, const MatrixXfR& unary, const std::vector<float>& w,
                          const std::vector<float>& rho, double min_reliability) {
    const int64_t n = h.rows(), d = h.cols(), c = unary.cols();
    if (unary.rows() != n || static_cast<int64_t>(w.size()) != n ||
        (!rho.empty() && static_cast<int64_t>(rho.size()) != n)) {
        throw Error("SumEvidence: embeddings, unary, weights and reliability differ in rows");
    }
    constexpr int64_t kBlock = 8192;
    const int64_t blocks = (n + kBlock - 1) / kBlock;
    // Per-block partial sums, combined in block order so the result does not depend on threads.
    std::vector<ClassEvidence> part(static_cast<size_t>(blocks));
    tbb::parallel_for(int64_t{0}, blocks, [&](int64_t b) {
        ClassEvidence& e = part[static_cast<size_t>(b)];
        e.sums = Eigen::MatrixXd::Zero(c, d);
        e.weight.assign(static_cast<size_t>(c), 0.0);
        e.count.assign(static_cast<size_t>(c), 0);
        e.all_weight.assign(static_cast<size_t>(c), 0.0);
        for (int64_t v = b * kBlock; v < std::min(n, (b + 1) * kBlock); ++v) {
            Eigen::Index best = 0;
            unary.row(v).maxCoeff(&best);
            const double wv = w[static_cast<size_t>(v)];
            e.all_weight[static_cast<size_t>(best)] += wv;
            if (!rho.empty() && !(rho[static_cast<size_t>(v)] >= min_reliability)) continue;
            e.sums.row(best) += wv * h.row(v).cast<double>();
            e.weight[static_cast<size_t>(best)] += wv;
            ++e.count[static_cast<size_t>(best)];
        }
    });
    ClassEvidence ev;
    ev.sums = Eigen::MatrixXd::Zero(c, d);
    ev.weight.assign(static_cast<size_t>(c), 0.0);
    ev.count.assign(static_cast<size_t>(c), 0);
    ev.all_weight.assign(static_cast<size_t>(c), 0.0);
    for (const ClassEvidence& e : part) {
        ev.sums += e.sums;
        for (size_t k = 0; k < static_cast<size_t>(c); ++k) {
            ev.count[k] += e.count[k];
            ev.weight[k] += e.weight[k];
            ev.all_weight[k] += e.all_weight[k];
        }
    }
    return ev;
}

SceneAdaptiveResult SceneAdaptivePrototypes(const MatrixXfR& h, const MatrixXfR& unary,
                                            const std::vector<float>& w, const MatrixXfR& t,
                                            double eta) {
    AdaptOptions options;
    options.eta = eta;
    options.min_reliability = 0.0;
    options.reliable_share = false;
    options.Validate();
    return AdaptPrototypes(SumEvidence(h, unary, w, {}, 0.0), t, options);
}

SceneAdaptiveResult AdaptPrototypes(const ClassEvidence& ev, const MatrixXfR& t,
                                    const AdaptOptions& options) {
    options.Validate();
    const int64_t c = t.rows(), d = t.cols();
    if (ev.sums.rows() != c || ev.sums.cols() != d || static_cast<int64_t>(ev.weight.size()) != c ||
        static_cast<int64_t>(ev.count.size()) != c ||
        (options.reliable_share && static_cast<int64_t>(ev.all_weight.size()) != c)) {
        throw Error("AdaptPrototypes: evidence and prototypes differ in shape");
    }
    SceneAdaptiveResult out;
    out.prototypes.resize(c, d);
    out.support = ev.count;
    out.support_weight = ev.weight;
    for (int64_t k = 0; k < c; ++k) {
        const auto kk = static_cast<size_t>(k);
        const Eigen::VectorXd tc = t.row(k).cast<double>().transpose();
        Eigen::VectorXd mu = tc;
        const double len = ev.sums.row(k).norm();
        if (out.support[kk] > 0 && out.support_weight[kk] > 0.0 && len > 0.0) {
            mu = ev.sums.row(k).transpose() /
                 len;  // dividing by sum w_v first does not change the direction
        }
        double eta = options.eta;
        if (options.reliable_share) {
            const double all = ev.all_weight[kk];
            eta *= all > 0.0 ? std::min(1.0, ev.weight[kk] / all) : 0.0;
        }
        Eigen::VectorXd mixed = (1.0 - eta) * tc + eta * mu;
        const double mlen = mixed.norm();
        out.prototypes.row(k) = (mlen > 0.0 ? mixed / mlen : tc).cast<float>().transpose();
    }
    return out;
}

}  // namespace utto::core

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "row_dots.hpp"
#include "utto/core/error.hpp"
#include "utto/core/prototypes.hpp"
#include "utto/core/tta.hpp"

namespace utto {
namespace {

/// Straightforward per-vertex implementation of METHOD §2.1, used as the oracle.
struct Naive {
    std::vector<std::vector<double>> unary, pbar;
    std::vector<double> rho_agree, rho_entropy, rho_mi;
};

std::vector<double> Softmax(const std::vector<double>& z) {
    double mx = z[0];
    for (double v : z) mx = std::max(mx, v);
    std::vector<double> p(z.size());
    double s = 0;
    for (size_t i = 0; i < z.size(); ++i) s += (p[i] = std::exp(z[i] - mx));
    for (double& v : p) v /= s;
    return p;
}

std::vector<double> CosLogits(const float* h, const core::MatrixXfR& t, double tau) {
    const int64_t d = t.cols();
    double hn = 0;
    for (int64_t k = 0; k < d; ++k) hn += double{h[k]} * h[k];
    hn = std::sqrt(hn);
    std::vector<double> z(static_cast<size_t>(t.rows()));
    for (int64_t c = 0; c < t.rows(); ++c) {
        double dot = 0;
        for (int64_t k = 0; k < d; ++k) dot += double{h[k]} * t(c, k);
        z[static_cast<size_t>(c)] = tau * dot / hn;
    }
    return z;
}

double H(const std::vector<double>& p) {
    double h = 0;
    for (double v : p)
        if (v > 0) h -= v * std::log(v);
    return h;
}

Naive NaiveTta(const std::vector<core::MatrixXfR>& views, const core::MatrixXfR& t, double tau) {
    Naive out;
    const int64_t n = views[0].rows(), c = t.rows();
    const double m = static_cast<double>(views.size());
    for (int64_t v = 0; v < n; ++v) {
        std::vector<double> pbar(static_cast<size_t>(c), 0.0),
            mean(static_cast<size_t>(t.cols()), 0.0);
        std::vector<int> amax;
        double hsum = 0;
        for (const core::MatrixXfR& view : views) {
            const auto p = Softmax(CosLogits(view.row(v).data(), t, tau));
            amax.push_back(static_cast<int>(std::max_element(p.begin(), p.end()) - p.begin()));
            for (int64_t k = 0; k < c; ++k)
                pbar[static_cast<size_t>(k)] += p[static_cast<size_t>(k)] / m;
            for (int64_t k = 0; k < t.cols(); ++k) mean[static_cast<size_t>(k)] += view(v, k) / m;
            hsum += H(p);
        }
        std::vector<float> meanf(mean.begin(), mean.end());
        out.unary.push_back(Softmax(CosLogits(meanf.data(), t, tau)));
        const int best =
            static_cast<int>(std::max_element(pbar.begin(), pbar.end()) - pbar.begin());
        const double agree = static_cast<double>(std::count(amax.begin(), amax.end(), best)) / m;
        out.rho_agree.push_back(agree * pbar[static_cast<size_t>(best)]);
        out.rho_entropy.push_back(1.0 - H(pbar) / std::log(static_cast<double>(c)));
        out.rho_mi.push_back(1.0 - (H(pbar) - hsum / m) / std::log(static_cast<double>(c)));
        out.pbar.push_back(pbar);
    }
    return out;
}

TEST(Tta, MatchesTheNaiveDefinitionForEveryReliabilityMode) {
    std::mt19937 rng(7);
    std::normal_distribution<float> g;
    const int64_t n = 100, d = 12, c = 5;
    core::MatrixXfR t(c, d);
    for (int64_t i = 0; i < t.size(); ++i) t.data()[i] = g(rng);
    t.rowwise().normalize();
    std::vector<core::MatrixXfR> views(4, core::MatrixXfR(n, d));
    for (auto& v : views)
        for (int64_t i = 0; i < v.size(); ++i) v.data()[i] = g(rng);
    std::vector<core::FeatureView> fv;
    for (const auto& v : views) fv.push_back({v.data(), n, d});
    const Naive want = NaiveTta(views, t, 10.0);
    for (auto mode : {core::ReliabilityMode::kAgreement, core::ReliabilityMode::kEntropy,
                      core::ReliabilityMode::kMutualInformation}) {
        core::TtaOptions opt;
        opt.tau = 10.0;
        opt.reliability = mode;
        const core::TtaResult got = core::AggregateViews(fv, t, opt);
        for (int64_t v = 0; v < n; ++v) {
            for (int64_t k = 0; k < c; ++k)
                EXPECT_NEAR(got.unary(v, k),
                            want.unary[static_cast<size_t>(v)][static_cast<size_t>(k)], 2e-5);
            const double rho =
                mode == core::ReliabilityMode::kAgreement ? want.rho_agree[static_cast<size_t>(v)]
                : mode == core::ReliabilityMode::kEntropy ? want.rho_entropy[static_cast<size_t>(v)]
                                                          : want.rho_mi[static_cast<size_t>(v)];
            EXPECT_NEAR(got.reliability[static_cast<size_t>(v)], std::clamp(rho, 0.0, 1.0), 2e-5);
            for (int64_t k = 0; k < d; ++k) {
                const double mean =
                    (views[0](v, k) + views[1](v, k) + views[2](v, k) + views[3](v, k)) / 4.0;
                EXPECT_NEAR(got.mean_embedding(v, k), mean, 1e-5);
            }
        }
    }
}

TEST(Tta, StreamingPathMatchesTheMaterialisedMeanEmbedding) {
    // Refine streams the views: evidence summed during aggregation and Y~ from a second pass must
    // equal SceneAdaptivePrototypes + CosineSoftmax on the stored H-bar.
    std::mt19937 rng(9);
    std::normal_distribution<float> g;
    const int64_t n = 5000, d = 40, c = 7;  // several evidence chunks, a ragged last block
    core::MatrixXfR t(c, d);
    for (int64_t i = 0; i < t.size(); ++i) t.data()[i] = g(rng);
    t.rowwise().normalize();
    std::vector<core::MatrixXfR> views(3, core::MatrixXfR(n, d));
    for (auto& v : views) {
        for (int64_t i = 0; i < n; ++i)
            v.row(i) =
                t.row(i % c) + 0.8f * core::MatrixXfR::NullaryExpr(1, d, [&] { return g(rng); });
    }
    std::vector<core::FeatureView> fv;
    for (const auto& v : views) fv.push_back({v.data(), n, d});
    core::TtaOptions opt;
    opt.tau = 20.0;
    const core::WeightOptions weight;
    const core::TtaResult full = core::AggregateViews(fv, t, opt);
    std::vector<float> w(static_cast<size_t>(n));
    for (int64_t v = 0; v < n; ++v)
        w[static_cast<size_t>(v)] =
            static_cast<float>(weight(full.reliability[static_cast<size_t>(v)]));
    const core::SceneAdaptiveResult want =
        core::SceneAdaptivePrototypes(full.mean_embedding, full.unary, w, t, 0.3);
    const core::MatrixXfR want_y =
        core::CosineSoftmax(full.mean_embedding, want.prototypes, opt.tau);

    core::ClassEvidence ev;
    const core::TtaResult got = core::AggregateViewsWithEvidence(fv, t, opt, weight, &ev);
    EXPECT_EQ(got.mean_embedding, full.mean_embedding);  // kept, since evidence was asked for
    EXPECT_EQ(got.unary, full.unary);
    EXPECT_EQ(got.reliability, full.reliability);
    core::AdaptOptions plain;
    plain.eta = 0.3;
    plain.min_reliability = 0.0;
    plain.reliable_share = false;
    const core::SceneAdaptiveResult adapted = core::AdaptPrototypes(ev, t, plain);
    EXPECT_EQ(adapted.support, want.support);
    for (int64_t k = 0; k < c; ++k)
        EXPECT_NEAR(adapted.support_weight[static_cast<size_t>(k)],
                    want.support_weight[static_cast<size_t>(k)], 1e-6);
    EXPECT_LT((adapted.prototypes - want.prototypes).cwiseAbs().maxCoeff(), 1e-6f);
    EXPECT_LT((core::CosineSoftmax(got.mean_embedding, adapted.prototypes, opt.tau) - want_y)
                  .cwiseAbs()
                  .maxCoeff(),
              1e-5f);
    // Evidence from the confident vertices only, with eta scaled by each class's reliable share:
    // the same as summing the stored H-bar with the threshold.
    const double threshold = 0.6;
    const core::ClassEvidence want_gated =
        core::SumEvidence(full.mean_embedding, full.unary, w, full.reliability, threshold);
    int64_t kept = 0;
    for (int64_t k = 0; k < c; ++k) kept += want_gated.count[static_cast<size_t>(k)];
    ASSERT_GT(kept, n / 10);  // the threshold keeps some vertices and drops others
    ASSERT_LT(kept, n);
    core::ClassEvidence gated;
    (void)core::AggregateViewsWithEvidence(fv, t, opt, weight, &gated, threshold);
    EXPECT_EQ(gated.count, want_gated.count);
    for (int64_t k = 0; k < c; ++k) {
        const auto kk = static_cast<size_t>(k);
        EXPECT_NEAR(gated.weight[kk], want_gated.weight[kk], 1e-6);
        EXPECT_NEAR(gated.all_weight[kk], want.support_weight[kk], 1e-6);  // every argmax vertex
        EXPECT_LT((gated.sums.row(k) - want_gated.sums.row(k)).cwiseAbs().maxCoeff(), 1e-4);
    }
    core::AdaptOptions shared;
    shared.eta = 0.3;
    shared.min_reliability = threshold;
    const core::SceneAdaptiveResult a1 = core::AdaptPrototypes(gated, t, shared);
    const core::SceneAdaptiveResult a2 = core::AdaptPrototypes(want_gated, t, shared);
    EXPECT_LT((a1.prototypes - a2.prototypes).cwiseAbs().maxCoeff(), 1e-6f);
    // Without evidence H-bar is not stored, and the rest is the same.
    const core::TtaResult lean = core::AggregateViewsWithEvidence(fv, t, opt, weight, nullptr);
    EXPECT_EQ(lean.mean_embedding.size(), 0);
    EXPECT_EQ(lean.unary, full.unary);
    EXPECT_EQ(lean.reliability, full.reliability);
}

TEST(Tta, AccumulatorIsBitIdenticalToTheAllAtOnceAggregation) {
    // Views added one at a time must give exactly the aggregation of all of them in memory:
    // ragged row counts and an odd dimension (unaligned rows), every reliability mode, with and
    // without the class evidence.
    std::mt19937 rng(21);
    std::normal_distribution<float> g;
    for (const auto& [n, d, c, m] :
         {std::array<int64_t, 4>{1, 5, 3, 2}, std::array<int64_t, 4>{1234, 37, 6, 3},
          std::array<int64_t, 4>{4100, 64, 20, 8}}) {
        core::MatrixXfR t(c, d);
        for (int64_t i = 0; i < t.size(); ++i) t.data()[i] = g(rng);
        t.rowwise().normalize();
        std::vector<core::MatrixXfR> views(static_cast<size_t>(m), core::MatrixXfR(n, d));
        for (auto& v : views) {
            for (int64_t i = 0; i < n; ++i)
                v.row(i) = t.row(i % c) +
                           0.9f * core::MatrixXfR::NullaryExpr(1, d, [&] { return g(rng); });
        }
        std::vector<core::FeatureView> fv;
        for (const auto& v : views) fv.push_back({v.data(), n, d});
        for (auto mode : {core::ReliabilityMode::kAgreement, core::ReliabilityMode::kEntropy,
                          core::ReliabilityMode::kMutualInformation}) {
            core::TtaOptions opt;
            opt.tau = 30.0;
            opt.reliability = mode;
            const core::WeightOptions weight;
            for (const bool with_evidence : {false, true}) {
                core::ClassEvidence want_ev, got_ev;
                const double threshold = with_evidence ? 0.5 : 0.0;
                const core::TtaResult want = core::AggregateViewsWithEvidence(
                    fv, t, opt, weight, with_evidence ? &want_ev : nullptr, threshold);
                core::TtaAccumulator acc(n, static_cast<int>(m), t, opt);
                for (const core::FeatureView& v : fv) acc.Add(v);
                EXPECT_EQ(acc.added(), m);
                const core::TtaResult got =
                    acc.Finish(weight, with_evidence ? &got_ev : nullptr, threshold);
                const std::string what = "n " + std::to_string(n) + " d " + std::to_string(d) +
                                         " mode " + core::ToString(mode) +
                                         (with_evidence ? " with evidence" : "");
                EXPECT_EQ(got.unary, want.unary) << what;
                EXPECT_EQ(got.reliability, want.reliability) << what;
                EXPECT_EQ(got.view_agreement, want.view_agreement) << what;
                EXPECT_EQ(got.mean_embedding, want.mean_embedding) << what;
                EXPECT_EQ(got_ev.sums, want_ev.sums) << what;
                EXPECT_EQ(got_ev.weight, want_ev.weight) << what;
                EXPECT_EQ(got_ev.count, want_ev.count) << what;
                EXPECT_EQ(got_ev.all_weight, want_ev.all_weight) << what;
            }
        }
    }
}

TEST(Tta, AccumulatorTakesIndexedViewsAsTheirExpandedMatrices) {
    // A view given as a table and a row per vertex aggregates exactly as the V x d matrix it
    // stands for.
    std::mt19937 rng(23);
    std::normal_distribution<float> g;
    const int64_t n = 777, d = 24, c = 5, table_rows = 50;
    core::MatrixXfR t(c, d);
    for (int64_t i = 0; i < t.size(); ++i) t.data()[i] = g(rng);
    t.rowwise().normalize();
    std::vector<core::MatrixXfR> tables(3, core::MatrixXfR(table_rows, d)), expanded;
    std::vector<std::vector<int32_t>> index(3, std::vector<int32_t>(static_cast<size_t>(n)));
    std::uniform_int_distribution<int32_t> pick(0, table_rows - 1);
    for (size_t m = 0; m < 3; ++m) {
        for (int64_t i = 0; i < tables[m].size(); ++i) tables[m].data()[i] = g(rng);
        core::MatrixXfR e(n, d);
        for (int64_t v = 0; v < n; ++v) {
            index[m][static_cast<size_t>(v)] = pick(rng);
            e.row(v) = tables[m].row(index[m][static_cast<size_t>(v)]);
        }
        expanded.push_back(e);
    }
    core::TtaOptions opt;
    opt.tau = 25.0;
    const core::WeightOptions weight;
    core::TtaAccumulator dense(n, 3, t, opt), indexed(n, 3, t, opt);
    for (size_t m = 0; m < 3; ++m) {
        dense.Add({expanded[m].data(), n, d});
        indexed.Add({tables[m].data(), n, d, index[m].data(), table_rows});
    }
    core::ClassEvidence ev_dense, ev_indexed;
    const core::TtaResult want = dense.Finish(weight, &ev_dense);
    const core::TtaResult got = indexed.Finish(weight, &ev_indexed);
    EXPECT_EQ(got.unary, want.unary);
    EXPECT_EQ(got.reliability, want.reliability);
    EXPECT_EQ(got.mean_embedding, want.mean_embedding);
    EXPECT_EQ(ev_indexed.sums, ev_dense.sums);
    // An index outside the table is an error, and the all-at-once path refuses indexed views.
    core::TtaAccumulator bad(n, 1, t, opt);
    index[0][5] = table_rows;
    EXPECT_THROW(bad.Add({tables[0].data(), n, d, index[0].data(), table_rows}), core::Error);
    const std::vector<core::FeatureView> fv = {
        {tables[0].data(), n, d, index[0].data(), table_rows}};
    EXPECT_THROW((void)core::AggregateViews(fv, t, opt), core::Error);
}

TEST(Tta, AccumulatorRejectsMisuse) {
    core::MatrixXfR t = core::MatrixXfR::Identity(2, 3);
    core::MatrixXfR h = core::MatrixXfR::Ones(4, 3), wrong = core::MatrixXfR::Ones(4, 2);
    EXPECT_THROW(core::TtaAccumulator(0, 1, t, {}), core::Error);
    core::TtaAccumulator acc(4, 2, t, {});
    EXPECT_THROW(acc.Add({wrong.data(), 4, 2}), core::Error);
    acc.Add({h.data(), 4, 3});
    EXPECT_THROW((void)acc.Finish({}, nullptr), core::Error);  // one view of two
    acc.Add({h.data(), 4, 3});
    EXPECT_THROW(acc.Add({h.data(), 4, 3}), core::Error);  // a third
    const core::TtaResult r = acc.Finish({}, nullptr);
    EXPECT_EQ(r.unary.rows(), 4);
}

TEST(Tta, BothPrototypeDotKernelsMatchAPlainProduct) {
    std::mt19937 rng(3);
    std::normal_distribution<float> g;
    // C: one partial tile, a full AVX2 tile, 24/25 around the AVX2 tile, 32/33 around the
    // AVX-512 one, 200 (many tiles); rows with remainders of the 4- and 8-row steps.
    for (int64_t c : {1, 5, 20, 24, 25, 32, 33, 200}) {
        for (const auto& [rows, d] :
             std::vector<std::pair<int64_t, int64_t>>{{19, 70}, {32, 768}, {5, 300}}) {
            core::MatrixXfR h(rows, d + 3), t(c, d);  // h with a leading dimension larger than d
            for (int64_t i = 0; i < h.size(); ++i) h.data()[i] = g(rng);
            for (int64_t i = 0; i < t.size(); ++i) t.data()[i] = g(rng);
            const Eigen::MatrixXd want =
                h.leftCols(d).cast<double>() * t.cast<double>().transpose();
            std::vector<int> widths{core::detail::kClassTile};
            if (core::detail::HasAvx512()) widths.push_back(core::detail::kClassTile512);
            for (int w : widths) {
                const core::detail::PackedPrototypes packed(t, w);
                core::MatrixXfR out(rows, c);
                core::detail::RowDots(h.data(), rows, h.cols(), packed, out.data());
                const double tol = 1e-5 * std::sqrt(static_cast<double>(d)) * 10;
                EXPECT_LT((out.cast<double>() - want).cwiseAbs().maxCoeff(), tol)
                    << "width " << w << ", C = " << c << ", rows = " << rows << ", d = " << d;
            }
        }
    }
}

TEST(Tta, HandComputedAgreement) {
    // T = e1, e2. Vertex 0: three views say class 0, one says class 1.
    core::MatrixXfR t(2, 2);
    t << 1, 0, 0, 1;
    const std::vector<std::array<float, 2>> h = {{1, 0}, {1, 0}, {1, 0}, {0, 1}};
    std::vector<core::MatrixXfR> views;
    std::vector<core::FeatureView> fv;
    for (const auto& x : h) views.emplace_back(core::MatrixXfR{{x[0], x[1]}});
    for (const auto& v : views) fv.push_back({v.data(), 1, 2});
    core::TtaOptions opt;
    opt.tau = 1.0;
    const core::TtaResult r = core::AggregateViews(fv, t, opt);
    const double p1 = std::exp(1.0) / (std::exp(1.0) + 1.0);  // softmax(1, 0)[0]
    const double pbar0 = (3 * p1 + (1 - p1)) / 4;
    EXPECT_NEAR(r.reliability[0], 0.75 * pbar0, 1e-6);
    EXPECT_NEAR(r.view_agreement[0], 0.75f, 1e-7);
    // Mean embedding (0.75, 0.25): cos = (0.9487, 0.3162).
    const double c0 = 0.75 / std::sqrt(0.625), c1 = 0.25 / std::sqrt(0.625);
    EXPECT_NEAR(r.unary(0, 0), std::exp(c0) / (std::exp(c0) + std::exp(c1)), 1e-6);
}

TEST(Prototypes, PromptEnsembleAveragesNormalisedEmbeddings) {
    // Class 0: templates (3, 0) and (0, 1) -> norm((1,0)+(0,1)) = (1,1)/sqrt2.
    const std::vector<float> e = {3, 0, 0, 1, /*class 1*/ 0, 2, 0, 5};
    const core::MatrixXfR t = core::PromptEnsemble(e.data(), 2, 2, 2);
    EXPECT_NEAR(t(0, 0), 1 / std::sqrt(2.0), 1e-7);
    EXPECT_NEAR(t(0, 1), 1 / std::sqrt(2.0), 1e-7);
    EXPECT_NEAR(t(1, 1), 1.0, 1e-7);
    const std::vector<float> zero = {0, 0};
    EXPECT_THROW(core::PromptEnsemble(zero.data(), 1, 1, 2), core::Error);
}

TEST(Prototypes, SceneAdaptiveHandCase) {
    core::MatrixXfR t(3, 2);
    t << 1, 0, 0, 1, -1, 0;
    // Two vertices predicted class 0 with weights 1 and 3; none of class 2.
    core::MatrixXfR h(3, 2), y(3, 3);
    h << 1, 1, 1, -1, 0, 2;
    y << 0.8f, 0.1f, 0.1f, 0.6f, 0.3f, 0.1f, 0.1f, 0.8f, 0.1f;
    const std::vector<float> w = {1.0f, 3.0f, 0.5f};
    const core::SceneAdaptiveResult r = core::SceneAdaptivePrototypes(h, y, w, t, 0.5);
    // mu_0 = norm(1*(1,1) + 3*(1,-1)) = norm(4, -2); t~_0 = norm(0.5 (1,0) + 0.5 mu_0).
    const Eigen::Vector2d mu0 = Eigen::Vector2d(4, -2).normalized();
    const Eigen::Vector2d t0 = (0.5 * Eigen::Vector2d(1, 0) + 0.5 * mu0).normalized();
    EXPECT_NEAR(r.prototypes(0, 0), t0.x(), 1e-6);
    EXPECT_NEAR(r.prototypes(0, 1), t0.y(), 1e-6);
    EXPECT_NEAR(r.prototypes(1, 1), 1.0, 1e-6);   // mu_1 = (0, 1) = t_1
    EXPECT_NEAR(r.prototypes(2, 0), -1.0, 1e-6);  // empty class keeps its text prototype
    EXPECT_EQ(r.support, (std::vector<int64_t>{2, 1, 0}));
    const core::SceneAdaptiveResult all = core::SceneAdaptivePrototypes(h, y, w, t, 1.0);
    EXPECT_NEAR(all.prototypes(0, 0), mu0.x(), 1e-6);
}

TEST(Prototypes, ConfidentEvidenceAndReliableShareHandCase) {
    core::MatrixXfR t(2, 2);
    t << 1, 0, 0, 1;
    // Three vertices predicted class 0 (reliability 0.95, 0.5, 0.92; weights 1, 2, 1), one class 1
    // (reliability 0.3).
    core::MatrixXfR h(4, 2), y(4, 2);
    h << 1, 1, 5, -5, 1, 3, 0, 2;
    y << 0.9f, 0.1f, 0.6f, 0.4f, 0.8f, 0.2f, 0.2f, 0.8f;
    const std::vector<float> w = {1.0f, 2.0f, 1.0f, 0.5f};
    const std::vector<float> rho = {0.95f, 0.5f, 0.92f, 0.3f};
    const core::ClassEvidence ev = core::SumEvidence(h, y, w, rho, 0.9);
    EXPECT_EQ(ev.count, (std::vector<int64_t>{2, 0}));  // vertex 1 (rho 0.5) and 3 are dropped
    EXPECT_DOUBLE_EQ(ev.weight[0], 2.0);
    EXPECT_DOUBLE_EQ(ev.all_weight[0], 4.0);
    EXPECT_DOUBLE_EQ(ev.all_weight[1], 0.5);
    EXPECT_DOUBLE_EQ(ev.sums(0, 0), 2.0);  // (1, 1) + (1, 3)
    EXPECT_DOUBLE_EQ(ev.sums(0, 1), 4.0);
    core::AdaptOptions o;
    o.eta = 0.5;
    o.min_reliability = 0.9;
    o.reliable_share = true;
    const core::SceneAdaptiveResult r = core::AdaptPrototypes(ev, t, o);
    // eta_0 = 0.5 * 2 / 4 = 0.25 toward mu_0 = norm(2, 4); class 1 has no reliable evidence.
    const Eigen::Vector2d mu0 = Eigen::Vector2d(2, 4).normalized();
    const Eigen::Vector2d t0 = (0.75 * Eigen::Vector2d(1, 0) + 0.25 * mu0).normalized();
    EXPECT_NEAR(r.prototypes(0, 0), t0.x(), 1e-6);
    EXPECT_NEAR(r.prototypes(0, 1), t0.y(), 1e-6);
    EXPECT_NEAR(r.prototypes(1, 1), 1.0, 1e-6);
    o.reliable_share = false;  // eta for every class
    const core::SceneAdaptiveResult flat = core::AdaptPrototypes(ev, t, o);
    const Eigen::Vector2d f0 = (0.5 * Eigen::Vector2d(1, 0) + 0.5 * mu0).normalized();
    EXPECT_NEAR(flat.prototypes(0, 0), f0.x(), 1e-6);
    o.min_reliability = 1.5;
    EXPECT_THROW(core::AdaptPrototypes(ev, t, o), core::ConfigError);
}

}  // namespace
}  // namespace utto

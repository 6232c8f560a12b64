#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <random>

#include "utto/core/error.hpp"
#include "utto/core/refine.hpp"
#include "utto/core/tta.hpp"

namespace utto {
namespace {

/// A planted problem: points on a plane strip in four piecewise-constant label regions; every view
/// embeds a vertex as its class prototype plus noise that is partly shared across views (the
/// backbone's systematic error) and partly per view.
struct Planted {
    core::Points3f positions;
    std::vector<int> truth;
    core::MatrixXfR prototypes;
    std::vector<core::MatrixXfR> views;
    core::MatrixXfR phi;
};

Planted MakePlanted(uint32_t seed) {
    std::mt19937 rng(seed);
    std::normal_distribution<float> g;
    const int nx = 80, ny = 30, c = 4, d = 16, m = 6;
    Planted p;
    p.positions.resize(nx * ny, 3);
    for (int i = 0; i < nx; ++i) {
        for (int j = 0; j < ny; ++j) {
            p.positions.row(i * ny + j) << 0.02f * static_cast<float>(i),
                0.02f * static_cast<float>(j), 0.0f;
            p.truth.push_back(i * c / nx);
        }
    }
    p.prototypes.resize(c, d);
    for (int64_t i = 0; i < p.prototypes.size(); ++i) p.prototypes.data()[i] = g(rng);
    p.prototypes.rowwise().normalize();
    const int64_t n = p.positions.rows();
    core::MatrixXfR shared(n, d);
    for (int64_t i = 0; i < shared.size(); ++i) shared.data()[i] = 0.5f * g(rng);
    for (int v = 0; v < m; ++v) {
        core::MatrixXfR h(n, d);
        for (int64_t i = 0; i < n; ++i) {
            h.row(i) = p.prototypes.row(p.truth[static_cast<size_t>(i)]) + shared.row(i);
            for (int k = 0; k < d; ++k) h(i, k) += 0.4f * g(rng);
        }
        p.views.push_back(std::move(h));
    }
    // phi: a noisy one-hot of the region, like an image encoder that sees object boundaries.
    p.phi = core::MatrixXfR::Zero(n, c);
    for (int64_t i = 0; i < n; ++i) {
        p.phi(i, p.truth[static_cast<size_t>(i)]) = 1.0f;
        for (int k = 0; k < c; ++k) p.phi(i, k) += 0.3f * g(rng);
    }
    return p;
}

double Accuracy(const core::MatrixXfR& probs, const std::vector<int>& truth) {
    int ok = 0;
    for (int64_t i = 0; i < probs.rows(); ++i) {
        Eigen::Index best = 0;
        probs.row(i).maxCoeff(&best);
        ok += best == truth[static_cast<size_t>(i)] ? 1 : 0;
    }
    return static_cast<double>(ok) / static_cast<double>(probs.rows());
}

/// Refine's inputs over a planted scene (positions, views, prototypes; no phi). The views refer to
/// `p` and to this object, which therefore stays where it is made.
struct PlantedInputs {
    explicit PlantedInputs(const Planted& p) {
        for (const auto& v : p.views) views.push_back({v.data(), v.rows(), v.cols()});
        in.positions = &p.positions;
        in.views = views;
        in.prototypes = &p.prototypes;
    }
    PlantedInputs(const PlantedInputs&) = delete;
    PlantedInputs& operator=(const PlantedInputs&) = delete;
    std::vector<core::FeatureView> views;
    core::RefineInputs in;
};

TEST(Refine, PlantedProblemIsMeasurablyImproved) {
    const Planted p = MakePlanted(42);
    const PlantedInputs planted(p);
    core::RefineInputs in = planted.in;
    in.phi = &p.phi;
    core::RefineOptions opt;
    opt.tta.tau = 10.0;
    const core::RefineResult r = core::Refine(in, opt);
    const double unary = Accuracy(r.unary, p.truth), refined = Accuracy(r.probs, p.truth);
    EXPECT_LT(unary, 0.9) << "the planted problem must be hard for the unary";
    EXPECT_GT(refined, unary + 0.05) << "unary " << unary << " refined " << refined;
    EXPECT_EQ(r.solve.termination, core::CgTermination::kConverged) << r.solve.BriefReport();
    EXPECT_GT(r.geo_edges, 0);
    EXPECT_GT(r.sem_edges, 0);
    for (int64_t i = 0; i < r.probs.rows(); ++i) {
        EXPECT_NEAR(r.probs.row(i).cast<double>().sum(), 1.0, 1e-6);
        EXPECT_GE(r.probs.row(i).minCoeff(), -1e-9);
    }
    EXPECT_LT(r.simplex_deviation, 1e-4);  // the raw CG solution is already (nearly) on the simplex
    // Uncertainty is structured: unary mistakes have lower reliability on average.
    double rho_ok = 0, rho_bad = 0;
    int n_ok = 0, n_bad = 0;
    for (int64_t i = 0; i < r.unary.rows(); ++i) {
        Eigen::Index best = 0;
        r.unary.row(i).maxCoeff(&best);
        if (best == p.truth[static_cast<size_t>(i)]) {
            rho_ok += r.reliability[static_cast<size_t>(i)];
            ++n_ok;
        } else {
            rho_bad += r.reliability[static_cast<size_t>(i)];
            ++n_bad;
        }
    }
    EXPECT_GT(rho_ok / n_ok, rho_bad / n_bad);
}

// A caller's own aggregation (what 2D fusion hands over) is taken as the views' would be: given
// the views' AggregateViews result, Refine returns what it returns from the views themselves.
TEST(Refine, ACallersAggregationIsUsedAsTheViewsWouldBe) {
    const Planted p = MakePlanted(11);
    const PlantedInputs planted(p);
    core::RefineOptions opt;
    opt.tta.tau = 10.0;
    const core::RefineResult from_views = core::Refine(planted.in, opt);
    const core::TtaResult aggregated = core::AggregateViews(planted.views, p.prototypes, opt.tta);
    core::RefineInputs in;
    in.positions = &p.positions;
    in.prototypes = &p.prototypes;
    in.aggregated = &aggregated;
    const core::RefineResult from_aggregate = core::Refine(in, opt);
    EXPECT_EQ(from_aggregate.reliability, from_views.reliability);
    EXPECT_EQ(from_aggregate.prototype_support, from_views.prototype_support);
    EXPECT_LT((from_aggregate.adapted_unary - from_views.adapted_unary).cwiseAbs().maxCoeff(),
              1e-5f);
    EXPECT_LT((from_aggregate.probs - from_views.probs).cwiseAbs().maxCoeff(), 1e-4f);
    EXPECT_EQ(from_aggregate.labels, from_views.labels);
    // Without H-bar, eta must be 0 (and the prototypes are then not needed).
    core::TtaResult no_embedding = aggregated;
    no_embedding.mean_embedding = core::MatrixXfR();
    in.aggregated = &no_embedding;
    EXPECT_THROW(core::Refine(in, opt), core::Error);
    opt.adapt.eta = 0.0;
    in.prototypes = nullptr;
    const core::RefineResult r = core::Refine(in, opt);
    EXPECT_EQ(r.probs.rows(), p.positions.rows());
    core::TtaResult short_rows = aggregated;
    short_rows.reliability.pop_back();
    in.aggregated = &short_rows;
    EXPECT_THROW(core::Refine(in, opt), core::Error);
}

TEST(Refine, NoConsistencyTermsGiveTheAdaptedUnary) {
    const Planted p = MakePlanted(3);
    const PlantedInputs planted(p);
    core::RefineInputs in = planted.in;
    core::RefineOptions opt;
    opt.lambda_g = 0.0;
    opt.lambda_s = 0.0;
    opt.adapt.eta = 0.0;
    const core::RefineResult r = core::Refine(in, opt);
    EXPECT_LT((r.probs - r.unary).cwiseAbs().maxCoeff(), 1e-5f);  // W X = W Y has X = Y
}

TEST(Refine, GatedEdgesBetweenFullyConfidentVerticesDoNotSmooth) {
    // With w_v = 1 everywhere (w_min = 1) the uncertainty gate 1 - min(w_i, w_j) removes every
    // edge, so the solve returns Y~; ungated, the same graph changes the probabilities.
    const Planted p = MakePlanted(4);
    const PlantedInputs planted(p);
    core::RefineInputs in = planted.in;
    core::RefineOptions opt;
    opt.weight.w_min = 1.0;
    opt.adapt.eta = 0.0;
    opt.edge_gate = core::EdgeGate::kUncertain;
    const core::RefineResult gated = core::Refine(in, opt);
    EXPECT_GT(gated.geo_edges, 0);
    EXPECT_LT((gated.probs - gated.adapted_unary).cwiseAbs().maxCoeff(), 1e-5f);
    opt.edge_gate = core::EdgeGate::kNone;
    const core::RefineResult plain = core::Refine(in, opt);
    EXPECT_GT((plain.probs - plain.adapted_unary).cwiseAbs().maxCoeff(), 1e-2f);
}

TEST(Refine, RejectsBadShapesAndOptions) {
    const Planted p = MakePlanted(1);
    std::vector<core::FeatureView> fv = {
        {p.views[0].data(), p.views[0].rows() - 1, p.views[0].cols()}};
    core::RefineInputs in;
    in.positions = &p.positions;
    in.views = fv;
    in.prototypes = &p.prototypes;
    EXPECT_THROW(core::Refine(in, core::RefineOptions()), core::Error);
    fv[0].rows = p.views[0].rows();
    core::RefineOptions bad;
    bad.lambda_g = -1;
    try {
        core::Refine(in, bad);
        FAIL();
    } catch (const core::ConfigError& e) {
        EXPECT_NE(std::string(e.what()).find("lambda_g = -1"), std::string::npos);
    }
}

TEST(RefineOptions, ToJsonRecordsEveryFieldUnderTheNameValidateUses) {
    core::RefineOptions o;
    o.tta.tau = 12.5;
    o.tta.reliability = core::ReliabilityMode::kEntropy;
    o.weight.w_min = 0.2;
    o.weight.gamma = 3.0;
    o.adapt.eta = 0.25;
    o.adapt.min_reliability = 0.7;
    o.adapt.reliable_share = false;
    o.edge_gate = core::EdgeGate::kNone;
    o.geo.source = core::GeometricGraphSource::kMeshEdges;
    o.geo.k = 7;
    o.geo.sigma = 0.03;
    o.geo.oriented_normals = false;
    o.geo.plane = 0.25;
    o.sem.k = 6;
    o.sem.sigma = 0.5;
    o.sem.radius = 0.4;
    o.sem.search_dims = 3;
    o.sem.candidates = 5;
    o.lambda_g = 2.0;
    o.lambda_s = 0.75;
    o.cg.relative_tolerance = 1e-5;
    o.cg.max_iterations = 77;
    o.cg.residual_refresh = 9;
    const nlohmann::json expected = nlohmann::json::parse(R"({
        "tta": {"tau": 12.5, "reliability": "entropy"},
        "weight": {"w_min": 0.2, "gamma": 3.0},
        "eta": 0.25,
        "prototype_min_reliability": 0.7,
        "prototype_reliable_share": false,
        "edge_gate": "none",
        "geo": {"source": "mesh", "k": 7, "sigma": 0.03, "oriented_normals": false, "plane": 0.25},
        "sem": {"k": 6, "sigma": 0.5, "radius": 0.4, "search_dims": 3, "candidates": 5},
        "lambda_g": 2.0,
        "lambda_s": 0.75,
        "cg": {"relative_tolerance": 1e-5, "max_iterations": 77, "residual_refresh": 9}})");
    EXPECT_EQ(o.ToJson(), expected);
}

}  // namespace
}  // namespace utto

#include "utto/core/refine.hpp"

#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "utto/core/consistency_system.hpp"
#include "utto/core/error.hpp"
#include "utto/core/prototypes.hpp"
#include "utto/core/spatial_order.hpp"
#include "utto/core/stopwatch.hpp"

namespace utto::core {

void RefineOptions::Validate() const {
    tta.Validate();
    weight.Validate();
    geo.Validate();
    sem.Validate();
    cg.Validate();
    adapt.Validate();
    if (!(lambda_g >= 0.0))
        throw ConfigError("lambda_g = " + std::to_string(lambda_g) + ": must be >= 0");
    if (!(lambda_s >= 0.0))
        throw ConfigError("lambda_s = " + std::to_string(lambda_s) + ": must be >= 0");
}

nlohmann::json RefineOptions::ToJson() const {
    return {{"tta", tta.ToJson()},
            {"weight", weight.ToJson()},
            {"eta", adapt.eta},
            {"prototype_min_reliability", adapt.min_reliability},
            {"prototype_reliable_share", adapt.reliable_share},
            {"geo", geo.ToJson()},
            {"sem", sem.ToJson()},
            {"lambda_g", lambda_g},
            {"lambda_s", lambda_s},
            {"edge_gate", EdgeGateName(edge_gate)},
            {"cg", cg.ToJson()}};
}

RefineResult Refine(const RefineInputs& in, const RefineOptions& opt) {
    opt.Validate();
    if (!in.positions) throw Error("Refine: positions are required");
    if (!in.prototypes && !(in.aggregated && opt.adapt.eta == 0.0))
        throw Error("Refine: prototypes are required");
    const int64_t n = in.positions->rows();
    if (n == 0) throw Error("Refine: the scene has no vertices");
    if (in.aggregated) {
        const TtaResult& a = *in.aggregated;
        if (a.unary.rows() != n || static_cast<int64_t>(a.reliability.size()) != n)
            throw Error("Refine: the aggregation has " + std::to_string(a.unary.rows()) +
                        " rows for " + std::to_string(n) + " vertices");
        if (opt.adapt.eta > 0.0 && a.mean_embedding.rows() != n)
            throw Error("Refine: scene-adaptive prototypes (eta > 0) need the aggregation's H-bar");
    }
    for (const FeatureView& v : in.views) {
        if (v.rows != n)
            throw Error("Refine: a view has " + std::to_string(v.rows) + " rows for " +
                        std::to_string(n) + " vertices");
    }
    if (in.phi && in.phi->rows() > 0 && in.phi->rows() != n) {
        throw Error("Refine: phi has " + std::to_string(in.phi->rows()) + " rows for " +
                    std::to_string(n) + " vertices");
    }
    RefineResult r;

    // §2.1 aggregation, reliability and weights in one pass over the views; H-bar is kept only
    // when the scene-adaptive prototypes need it (eta > 0).
    Stopwatch stage;
    ClassEvidence evidence;
    ClassEvidence* wanted = opt.adapt.eta > 0.0 ? &evidence : nullptr;
    TtaResult tta;
    if (in.aggregated != nullptr) {
        tta.unary = in.aggregated->unary;
        tta.reliability = in.aggregated->reliability;
        if (wanted) tta.mean_embedding = in.aggregated->mean_embedding;
    } else if (in.accumulated != nullptr) {
        tta = in.accumulated->Finish(opt.weight, wanted, opt.adapt.min_reliability);
    } else {
        tta = AggregateViewsWithEvidence(in.views, *in.prototypes, opt.tta, opt.weight, wanted,
                                         opt.adapt.min_reliability);
    }
    r.reliability = std::move(tta.reliability);
    r.weights.resize(static_cast<size_t>(n));
    tbb::parallel_for(int64_t{0}, n, [&](int64_t v) {
        r.weights[static_cast<size_t>(v)] =
            static_cast<float>(opt.weight(r.reliability[static_cast<size_t>(v)]));
    });
    if (in.aggregated != nullptr && wanted)
        evidence = SumEvidence(tta.mean_embedding, tta.unary, r.weights, r.reliability,
                               opt.adapt.min_reliability);
    r.unary = std::move(tta.unary);
    r.timings.tta_s =
        stage.Seconds() + (in.accumulated != nullptr ? in.accumulated->seconds() : 0.0);

    // §2.2 scene-adaptive prototypes and Y~ from H-bar.
    stage.Restart();
    if (opt.adapt.eta > 0.0) {
        SceneAdaptiveResult adapted = AdaptPrototypes(evidence, *in.prototypes, opt.adapt);
        r.adapted_unary = CosineSoftmax(tta.mean_embedding, adapted.prototypes, opt.tta.tau);
        tta.mean_embedding = MatrixXfR();
        r.prototype_support = std::move(adapted.support);
    } else {
        r.adapted_unary = r.unary;
    }
    r.timings.prototypes_s = stage.Seconds();

    // §2.3 graphs and the system, in a spatially coherent vertex order (results are mapped back).
    stage.Restart();
    const std::vector<int32_t> order = MortonOrder(*in.positions);
    const std::vector<int32_t> inverse = InvertOrder(order);
    const Points3f positions = GatherRows(*in.positions, order);
    Faces3i faces;
    if (in.faces && in.faces->rows() > 0) {
        faces.resize(in.faces->rows(), 3);
        for (int64_t f = 0; f < faces.rows(); ++f) {
            for (int j = 0; j < 3; ++j)
                faces(f, j) = inverse[static_cast<size_t>((*in.faces)(f, j))];
        }
    }
    GeometricGraphOptions geo = opt.geo;
    Points3f normals;
    if (in.normals && in.normals->rows() == n) {
        normals = GatherRows(*in.normals, order);
    } else {
        bool oriented = true;
        normals = EstimateNormals(positions, faces, geo.k, &oriented);
        geo.oriented_normals = oriented;
    }
    SparseGraph g_geo, g_sem;
    // The two graphs are independent; built side by side, one fills the other's serial stretches.
    tbb::parallel_invoke(
        [&] {
            if (opt.lambda_g > 0.0) g_geo = BuildGeometricGraph(positions, normals, faces, geo);
        },
        [&] {
            if (opt.lambda_s > 0.0 && in.phi && in.phi->rows() == n) {
                g_sem = BuildFeatureGraph(GatherRows(*in.phi, order), positions, opt.sem);
            }
        });
    r.geo_edges = g_geo.NumEdges();
    r.sem_edges = g_sem.NumEdges();
    r.geo_sigma = g_geo.sigma;
    r.sem_sigma = g_sem.sigma;
    std::vector<float> weights(static_cast<size_t>(n));
    tbb::parallel_for(int64_t{0}, n, [&](int64_t i) {
        weights[static_cast<size_t>(i)] =
            r.weights[static_cast<size_t>(order[static_cast<size_t>(i)])];
    });
    // With edge_gate = kUncertain an edge smooths only as much as one of its ends is uncertain.
    if (opt.lambda_g > 0.0) GateEdges(g_geo, weights, opt.edge_gate);
    if (r.sem_edges > 0) GateEdges(g_sem, weights, opt.edge_gate);
    const ConsistencySystem system(weights, g_geo, opt.lambda_g, g_sem, opt.lambda_s);
    r.timings.graphs_s = stage.Seconds();

    // Solve from the warm start Y~.
    stage.Restart();
    const MatrixXfR y_tilde = GatherRows(r.adapted_unary, order);
    const MatrixXdR b = system.RightHandSide(y_tilde);
    MatrixXdR x = y_tilde.cast<double>();
    CgWorkspace work;
    r.solve = BlockCg(system, b, x, work, opt.cg);
    if (!r.solve.IsUsable()) throw Error("UTTO solve failed: " + r.solve.BriefReport());
    x = GatherRows(x, inverse);
    r.timings.solve_s = stage.Seconds();

    // The exact solution lies on the simplex (A 1 = w); remove the solver's round-off so outputs
    // do.
    const int64_t c = x.cols();
    r.probs.resize(n, c);
    r.labels.resize(static_cast<size_t>(n));
    r.confidence.resize(static_cast<size_t>(n));
    std::vector<double> deviation(static_cast<size_t>(n));
    tbb::parallel_for(int64_t{0}, n, [&](int64_t v) {
        auto row = x.row(v);
        deviation[static_cast<size_t>(v)] = std::abs(row.sum() - 1.0);
        row = row.cwiseMax(0.0);
        const double s = row.sum();
        if (s > 0.0)
            row /= s;
        else
            row.setConstant(1.0 / static_cast<double>(c));
        r.probs.row(v) = row.cast<float>();
        Eigen::Index best = 0;
        r.confidence[static_cast<size_t>(v)] = r.probs.row(v).maxCoeff(&best);
        r.labels[static_cast<size_t>(v)] = static_cast<int32_t>(best);
    });
    for (double dv : deviation) r.simplex_deviation = std::max(r.simplex_deviation, dv);
    return r;
}

}  // namespace utto::core

#pragma once
// UTTO, the whole test-time optimisation from per-view embeddings (paper §3, METHOD §2).

#include <functional>
#include <span>
#include <vector>

#include "utto/core/cg.hpp"
#include "utto/core/graph.hpp"
#include "utto/core/prototypes.hpp"
#include "utto/core/reliability.hpp"
#include "utto/core/tta.hpp"

namespace utto::core {

struct RefineOptions {
    TtaOptions tta;        ///< tau and the reliability mode
    WeightOptions weight;  ///< W(rho)
    AdaptOptions adapt;    ///< scene-adaptive prototypes: eta, evidence threshold, per-class eta
    GeometricGraphOptions geo;  ///< E_geo graph
    FeatureGraphOptions sem;    ///< E_sem graph (used when phi is given)
    double lambda_g = 6.0;      ///< weight of E_geo
    double lambda_s = 0.1;      ///< weight of E_sem
    /// kUncertain: both graphs' affinities gated by the data weights, S_ij * (1 - min(w_i, w_j))
    EdgeGate edge_gate = EdgeGate::kNone;
    CgOptions cg;  ///< the sparse solve
    void Validate() const;
    /// The fields under their names (the parts as objects: tta, weight, geo, sem, cg), for run
    /// records.
    [[nodiscard]] nlohmann::json ToJson() const;
};

/// Everything the refinement reads. Pointers stay owned by the caller.
struct RefineInputs {
    const Points3f* positions = nullptr;
    const Points3f* normals = nullptr;   ///< optional (nullptr or 0 rows: estimated)
    const Faces3i* faces = nullptr;      ///< optional
    std::span<const FeatureView> views;  ///< H^(1..M), identity first
    /// Instead of `views`: the views already added one by one (with the same tta options); Refine
    /// finishes it.
    TtaAccumulator* accumulated = nullptr;
    /// Instead of `views` or `accumulated`: an aggregation made by the caller (H-bar, Y and rho
    /// per vertex; 2D fusion's, whose "views" are the frames). H-bar may be empty when
    /// options.adapt.eta is 0; `prototypes` is then not read.
    const TtaResult* aggregated = nullptr;
    const MatrixXfR* prototypes =
        nullptr;  ///< T, C x d unit rows (prompt ensemble applied); optional with `aggregated`
    const MatrixXfR* phi = nullptr;  ///< optional V x e image-encoder features
};

struct RefineTimings {
    double tta_s = 0.0;         ///< aggregation of the views, reliability
    double prototypes_s = 0.0;  ///< scene-adaptive prototypes and Y~
    double graphs_s = 0.0;      ///< normals, both graphs, system assembly
    double solve_s = 0.0;       ///< CG
};

struct RefineResult {
    MatrixXfR probs;          ///< X*, V x C, rows on the simplex
    MatrixXfR unary;          ///< Y (backbone-only prediction from the mean embedding)
    MatrixXfR adapted_unary;  ///< Y~ (with the scene-adaptive prototypes)
    std::vector<float> reliability, weights;
    std::vector<int32_t> labels;    ///< argmax X* (class index 0..C-1)
    std::vector<float> confidence;  ///< max X*
    CgSummary solve;
    RefineTimings timings;
    int64_t geo_edges = 0, sem_edges = 0;
    double geo_sigma = 0.0, sem_sigma = 0.0;
    double simplex_deviation = 0.0;  ///< max |sum_c X*_vc - 1| before the final clean-up
    std::vector<int64_t> prototype_support;
};

/// Runs METHOD §2 end to end. Throws Error/ConfigError on bad shapes or options.
RefineResult Refine(const RefineInputs& inputs, const RefineOptions& options);

}  // namespace utto::core

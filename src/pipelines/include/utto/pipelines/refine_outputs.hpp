#pragma once
// The outputs that `utto refine` and `utto segment` share: labels.ply, probs.npy, unary.npy.

#include <nlohmann/json.hpp>
#include <vector>

#include "utto/core/refine.hpp"
#include "utto/io/atomic_file.hpp"

namespace utto::pipelines {

struct RefineOutputs {
    core::Scene labelled;           ///< geometry + per-vertex label, confidence, uncertainty
    double mean_uncertainty = 0.0;  ///< mean of u = 1 - rho
    double changed_fraction = 0.0;  ///< vertices whose label differs from the unary argmax
};

/// Builds the labelled scene (label = ids[class]) from `geometry` and writes labels.ply,
/// probs.npy and unary.npy into the staged output folder.
RefineOutputs WriteRefineOutputs(io::StagedOutputDir& out, const core::Scene& geometry,
                                 const core::RefineResult& r, const std::vector<int>& ids);

/// The run-record blocks of a refinement: "graphs" (edges and the sigmas used) and "solver" (the
/// CG summary and the simplex deviation before the final clean-up).
nlohmann::json RefineResultJson(const core::RefineResult& r);

}  // namespace utto::pipelines

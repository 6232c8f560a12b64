#pragma once
// `utto refine`: UTTO from per-view embeddings computed by an external backbone (METHOD §2).

#include <functional>
#include <string>

#include "utto/core/refine.hpp"

namespace utto::pipelines {

struct RefinePipelineConfig {
    std::string scene;             ///< the scene PLY the plan was made from
    std::string plan;              ///< plan.json from `utto tta-plan`
    std::string features_pattern;  ///< e.g. "DIR/view_{m}.npy"; {m} is replaced by the view index
    std::string text;              ///< T.npy: C x d or C x K x d text embeddings
    std::string classes;           ///< class list file (names, optional tab + id)
    std::string phi;               ///< optional PHI.npy, V x e image-encoder features
    std::string out_dir;
    core::RefineOptions refine;
    int threads = 0;
    std::string command_line;
    std::function<void(const std::string&)> progress;  ///< optional progress lines
};

struct RefinePipelineReport {
    int64_t vertices = 0;
    int classes = 0;
    int views = 0;
    core::CgSummary solve;
    core::RefineTimings timings;
    double load_s = 0.0, write_s = 0.0;
    double mean_uncertainty = 0.0;
    double changed_fraction = 0.0;  ///< vertices whose label differs from the unary argmax
    std::string out_dir;
};

/// Validates every input before anything is written, runs Refine, and writes OUT/labels.ply,
/// OUT/probs.npy, OUT/unary.npy and OUT/run.json. Throws FileError naming the bad file and field.
RefinePipelineReport RunRefine(const RefinePipelineConfig& config);

/// Replaces "{m}" in `pattern` by `m`; throws Error if the pattern has no "{m}" and there are
/// several views.
std::string ViewPath(const std::string& pattern, int m, int views);

}  // namespace utto::pipelines

#pragma once
// `utto eval-recon`: accuracy, completeness and F-score of a reconstructed mesh against a reference.

#include <string>

#include "utto/recon/surface_metrics.hpp"

namespace utto::pipelines {

struct EvalReconConfig {
    std::string mesh;
    std::string reference;
    std::string out_json;  ///< optional: write the metrics here
    std::string command_line;
    recon::SurfaceMetricsConfig metrics;

    /// Throws ConfigError naming the field and bound.
    void Validate() const;
};

/// Reads both meshes (colours dropped), compares them and optionally writes a JSON record.
recon::SurfaceMetrics RunEvalRecon(const EvalReconConfig& config);

}  // namespace utto::pipelines

#pragma once
// Surface reconstruction quality against a reference surface (docs/method.md §1.8):
// accuracy (reconstruction -> reference), completeness (reference -> reconstruction) and
// precision / recall / F-score at distance thresholds, on points sampled uniformly by area.

#include <vector>

#include "utto/core/types.hpp"

namespace utto::recon {

struct SurfaceMetricsConfig {
    double sample_spacing = 0.005;    ///< about one sample per spacing^2 of area (m)
    int64_t max_samples = 2'000'000;  ///< per mesh
    std::vector<double> thresholds = {0.01, 0.02, 0.05};
    uint64_t seed = 1;

    /// Throws ConfigError naming the field and bound.
    void Validate() const;
};

struct ThresholdScores {
    double threshold = 0, precision = 0, recall = 0, fscore = 0;
};

struct SurfaceMetrics {
    double accuracy_mean = 0, accuracy_median = 0;          ///< m
    double completeness_mean = 0, completeness_median = 0;  ///< m
    int64_t samples_estimate = 0, samples_reference = 0;
    std::vector<ThresholdScores> scores;
};

/// Samples points on a triangle mesh uniformly by area (vertices when it has no faces).
core::Points3f SampleSurface(const core::Scene& mesh, double spacing, int64_t max_samples,
                             uint64_t seed);

/// Compares `estimate` with `reference` (both meshes or point clouds).
SurfaceMetrics CompareSurfaces(const core::Scene& estimate, const core::Scene& reference,
                               const SurfaceMetricsConfig& config);

/// Distance from each point of `query` to its nearest point of `target` (kd-tree).
std::vector<double> NearestDistances(const core::Points3f& query, const core::Points3f& target);

}  // namespace utto::recon

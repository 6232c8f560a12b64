#pragma once
// Test-time augmentation aggregation (METHOD §2.1): per-view softmax with temperature, the mean
// embedding, the unary prediction and the reliability of every vertex, in one pass over the views.

#include <Eigen/Core>
#include <span>
#include <vector>

#include "utto/core/prototypes.hpp"
#include "utto/core/reliability.hpp"
#include "utto/core/types.hpp"

namespace utto {

/// One view's embeddings H^(m): V x d float32, row-major, already in the scene's vertex order.
struct FeatureView {
    const float* data = nullptr;
    int64_t rows = 0;
    int64_t cols = 0;
};

struct TtaOptions {
    double tau = 100.0;  ///< logit scale: z = tau * cos(h, t)
    ReliabilityMode reliability = ReliabilityMode::kAgreement;
    void Validate() const;
};

struct TtaResult {
    MatrixXfR mean_embedding;      ///< H-bar, V x d
    MatrixXfR unary;               ///< Y = softmax(tau cos(H-bar, T)), V x C
    std::vector<float> reliability;  ///< rho_v in [0, 1]
    std::vector<float> view_agreement;  ///< fraction of views agreeing with the mean prediction's argmax
};

/// Aggregates M views against unit-norm class prototypes T (C x d). Rows of zero norm give uniform
/// probabilities. Throws Error on inconsistent shapes.
TtaResult AggregateViews(std::span<const FeatureView> views, const MatrixXfR& prototypes, const TtaOptions& options);

/// softmax_c(tau * cos(h_v, t_c)) for every row of H against unit-norm prototypes T, in parallel.
MatrixXfR CosineSoftmax(const MatrixXfR& h, const MatrixXfR& prototypes, double tau);

/// AggregateViews without materialising H-bar (mean_embedding stays empty): the views are read
/// once, and the class evidence with w_v = weight(rho_v) is summed on the way (deterministic for
/// any thread count).
TtaResult AggregateViewsWithEvidence(std::span<const FeatureView> views, const MatrixXfR& prototypes, const TtaOptions& options,
                                     const WeightOptions& weight, ClassEvidence* evidence);

/// softmax_c(tau * cos(h-bar_v, t_c)) with h-bar the mean of the views, computed from the views
/// block by block (H-bar is never stored).
MatrixXfR MeanCosineSoftmax(std::span<const FeatureView> views, const MatrixXfR& prototypes, double tau);

}  // namespace utto

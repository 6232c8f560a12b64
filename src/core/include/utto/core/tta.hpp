#pragma once
// Test-time augmentation aggregation (METHOD §2.1): per-view softmax with temperature, the mean
// embedding, the unary prediction and the reliability of every vertex, in one pass over the views.

#include <Eigen/Core>
#include <nlohmann/json_fwd.hpp>
#include <span>
#include <vector>

#include "utto/core/prototypes.hpp"
#include "utto/core/reliability.hpp"
#include "utto/core/types.hpp"

namespace utto::core {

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
    /// The fields under their names, for run records.
    [[nodiscard]] nlohmann::json ToJson() const;
};

struct TtaResult {
    MatrixXfR mean_embedding;        ///< H-bar, V x d
    MatrixXfR unary;                 ///< Y = softmax(tau cos(H-bar, T)), V x C
    std::vector<float> reliability;  ///< rho_v in [0, 1]
    std::vector<float>
        view_agreement;  ///< fraction of views agreeing with the mean prediction's argmax
};

/// Aggregates M views against unit-norm class prototypes T (C x d). Rows of zero norm give uniform
/// probabilities. Throws Error on inconsistent shapes.
TtaResult AggregateViews(std::span<const FeatureView> views, const MatrixXfR& prototypes,
                         const TtaOptions& options);

/// softmax_c(tau * cos(h_v, t_c)) for every row of H against unit-norm prototypes T, in parallel.
MatrixXfR CosineSoftmax(const MatrixXfR& h, const MatrixXfR& prototypes, double tau);

/// AggregateViews that also sums the class evidence with w_v = weight(rho_v) on the way
/// (deterministic for any thread count). H-bar is kept in mean_embedding only when evidence is
/// wanted (Y~ needs it then); without, the views are reduced block by block and H-bar never stored.
TtaResult AggregateViewsWithEvidence(std::span<const FeatureView> views,
                                     const MatrixXfR& prototypes, const TtaOptions& options,
                                     const WeightOptions& weight, ClassEvidence* evidence);

}  // namespace utto::core

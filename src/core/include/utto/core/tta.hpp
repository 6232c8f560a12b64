#pragma once
// Test-time augmentation aggregation (METHOD §2.1): per-view softmax with temperature, the mean
// embedding, the unary prediction and the reliability of every vertex, in one pass over the views.

#include <Eigen/Core>
#include <memory>
#include <nlohmann/json_fwd.hpp>
#include <span>
#include <vector>

#include "utto/core/prototypes.hpp"
#include "utto/core/reliability.hpp"
#include "utto/core/types.hpp"

namespace utto::core {

/// One view's embeddings H^(m): V x d float32, row-major, already in the scene's vertex order.
/// With `row_index` (TtaAccumulator only), `data` is a table of `table_rows` x d rows and vertex v
/// takes row row_index[v] (a backbone that embeds voxels shares one row among a voxel's vertices).
struct FeatureView {
    const float* data = nullptr;
    int64_t rows = 0;
    int64_t cols = 0;
    const int32_t* row_index = nullptr;
    int64_t table_rows = 0;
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
/// (deterministic for any thread count), V_c keeping the vertices with rho_v >=
/// evidence_min_reliability. H-bar is kept in mean_embedding only when evidence is wanted (Y~
/// needs it then); without, the views are reduced block by block and H-bar never stored.
TtaResult AggregateViewsWithEvidence(std::span<const FeatureView> views,
                                     const MatrixXfR& prototypes, const TtaOptions& options,
                                     const WeightOptions& weight, ClassEvidence* evidence,
                                     double evidence_min_reliability = 0.0);

/// AggregateViewsWithEvidence with the views given one at a time, so that each can be freed once
/// added: the running sums take V x (d + 2C + M) values where the views take M x V x d. The
/// results are bit-identical to the all-at-once aggregation's (every sum is taken in view order,
/// and the final reductions run on the same block storage).
class TtaAccumulator {
  public:
    /// For `views` views of `rows` x d embeddings against unit-norm prototypes T (C x d).
    TtaAccumulator(int64_t rows, int views, const MatrixXfR& prototypes, const TtaOptions& options);
    ~TtaAccumulator();
    TtaAccumulator(const TtaAccumulator&) = delete;
    TtaAccumulator& operator=(const TtaAccumulator&) = delete;

    /// Adds the next view (in plan order, identity first). Throws Error on a shape mismatch or
    /// when every view was already added.
    void Add(const FeatureView& view);
    /// After every view: the aggregation; with `evidence`, H-bar is kept in mean_embedding and the
    /// class evidence summed with w_v = weight(rho_v) (V_c: rho_v >= evidence_min_reliability).
    /// Once only: the sums are released.
    TtaResult Finish(const WeightOptions& weight, ClassEvidence* evidence,
                     double evidence_min_reliability = 0.0);

    [[nodiscard]] int added() const;
    [[nodiscard]] double seconds() const;  ///< spent in Add so far

  private:
    struct State;
    std::unique_ptr<State> s_;
};

}  // namespace utto::core

#pragma once
// Text prototypes: prompt ensembles and scene-adaptive prototypes (paper §3.2, METHOD §2.2).

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "utto/core/types.hpp"

namespace utto::core {

/// t_c = norm((1/K) sum_k norm(g(q_k(n_c)))) from text embeddings stored C x K x d row-major.
/// Throws Error if a class's embeddings average to zero.
MatrixXfR PromptEnsemble(const float* embeddings, int64_t classes, int64_t templates, int64_t dim);

/// The scene evidence of METHOD §2.2: per class c, the sum of w_v h-bar_v over V_c, the vertices
/// whose unary argmax is c and whose reliability is at least the evidence threshold (the paper's
/// "confident vertices"), their weight and their count; and the weight of every vertex whose argmax
/// is c, reliable or not.
struct ClassEvidence {
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>
        sums;                        ///< C x d (row-major: one class row is contiguous)
    std::vector<double> weight;      ///< sum of w_v over V_c
    std::vector<int64_t> count;      ///< |V_c|
    std::vector<double> all_weight;  ///< sum of w_v over every vertex whose argmax is c
};

/// How the scene-adaptive prototypes use the evidence.
struct AdaptOptions {
    double eta = 0.3;  ///< share of scene evidence: t~_c = norm((1 - eta_c) t_c + eta_c mu_c)
    /// V_c keeps the vertices with rho_v >= this (0: every vertex whose argmax is c)
    double min_reliability = 0.9;
    /// true: eta_c = eta * (the reliable share of c's weight, weight / all_weight), so that a class
    /// predicted mostly where the views disagree moves little. false: eta_c = eta.
    bool reliable_share = false;
    void Validate() const;
};

struct SceneAdaptiveResult {
    MatrixXfR prototypes;                ///< T~ (C x d, unit rows)
    std::vector<int64_t> support;        ///< |V_c|
    std::vector<double> support_weight;  ///< sum of w_v over V_c
};

/// The class evidence of H-bar (mean_embedding) with weights w_v: V_c = {v : argmax_c Y_v = c and
/// rho_v >= min_reliability} (`reliability` empty: every rho_v taken as 1). Sums are reduced in
/// index order.
ClassEvidence SumEvidence(const MatrixXfR& mean_embedding, const MatrixXfR& unary,
                          const std::vector<float>& weights, const std::vector<float>& reliability,
                          double min_reliability);

/// mu_c = norm(sum_{V_c} w_v h_v / sum_{V_c} w_v) (empty V_c gives mu_c = t_c), and
/// t~_c = norm((1 - eta_c) t_c + eta_c mu_c) with eta_c as AdaptOptions says.
SceneAdaptiveResult AdaptPrototypes(const ClassEvidence& evidence, const MatrixXfR& prototypes,
                                    const AdaptOptions& options);

/// SumEvidence with every vertex reliable, then AdaptPrototypes with a constant eta: the paper's
/// formula with V_c = {v : argmax_c Y_v = c}.
SceneAdaptiveResult SceneAdaptivePrototypes(const MatrixXfR& mean_embedding, const MatrixXfR& unary,
                                            const std::vector<float>& weights,
                                            const MatrixXfR& prototypes, double eta);

}  // namespace utto::core

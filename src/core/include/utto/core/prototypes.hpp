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

/// The scene evidence of METHOD §2.2: per class c, the sum of w_v h-bar_v over the vertices whose
/// unary argmax is c, their weight and their count.
struct ClassEvidence {
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>
        sums;                    ///< C x d (row-major: one class row is contiguous)
    std::vector<double> weight;  ///< sum of w_v per class
    std::vector<int64_t> count;  ///< |V_c|
};

struct SceneAdaptiveResult {
    MatrixXfR prototypes;                ///< T~ (C x d, unit rows)
    std::vector<int64_t> support;        ///< |V_c|
    std::vector<double> support_weight;  ///< sum of w_v over V_c
};

/// mu_c = norm(sum_{V_c} w_v h_v / sum_{V_c} w_v) with V_c = {v : argmax_c Y_v = c} (empty V_c
/// gives mu_c = t_c), and t~_c = norm((1 - eta) t_c + eta mu_c). Sums are reduced in index order.
SceneAdaptiveResult SceneAdaptivePrototypes(const MatrixXfR& mean_embedding, const MatrixXfR& unary,
                                            const std::vector<float>& weights,
                                            const MatrixXfR& prototypes, double eta);

/// The same from evidence already summed (e.g. by AggregateViewsWithEvidence).
SceneAdaptiveResult AdaptPrototypes(const ClassEvidence& evidence, const MatrixXfR& prototypes,
                                    double eta);

}  // namespace utto::core

#pragma once
// A planted segmentation problem shared by pipeline tests and benchmarks: a room-like slab of
// vertices in piecewise-constant label regions, and per-view "backbone" embeddings that are the
// region's class prototype plus noise shared across views (systematic error) and per view.

#include <cstdint>
#include <random>
#include <vector>

#include "utto/core/types.hpp"

namespace utto::testing {

struct PlantedScene {
    core::Scene scene;           ///< positions on a 3-D grid, normals +Z
    std::vector<int> truth;      ///< class index per vertex
    core::MatrixXfR prototypes;  ///< C x d unit rows
};

/// `n` random vertices in a 6 x 4 x 0.5 m slab; class = region along x (C stripes).
inline PlantedScene MakePlantedScene(int64_t n, int classes, int dim, uint32_t seed) {
    PlantedScene p;
    std::mt19937 rng(seed);
    std::normal_distribution<float> g;
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    p.scene.positions.resize(n, 3);
    p.scene.normals.resize(n, 3);
    for (int64_t i = 0; i < n; ++i) {
        const float x = 6.0f * u(rng), y = 4.0f * u(rng), z = 0.5f * u(rng);
        p.scene.positions.row(i) << x, y, z;
        p.scene.normals.row(i) << 0.0f, 0.0f, 1.0f;
        p.truth.push_back(
            std::min(classes - 1, static_cast<int>(x / 6.0f * static_cast<float>(classes))));
    }
    p.prototypes.resize(classes, dim);
    for (int64_t i = 0; i < p.prototypes.size(); ++i) p.prototypes.data()[i] = g(rng);
    p.prototypes.rowwise().normalize();
    return p;
}

/// View m's embeddings: prototype of the true class + shared noise (seeded per vertex) + view
/// noise.
inline core::MatrixXfR PlantedView(const PlantedScene& p, int m, float shared_sigma,
                                   float view_sigma, uint32_t seed) {
    const int64_t n = p.scene.NumVertices(), d = p.prototypes.cols();
    core::MatrixXfR h(n, d);
    std::mt19937 shared_rng(seed), view_rng(seed + 1000u * static_cast<uint32_t>(m + 1));
    std::normal_distribution<float> g;
    for (int64_t i = 0; i < n; ++i) {
        h.row(i) = p.prototypes.row(p.truth[static_cast<size_t>(i)]);
        for (int64_t k = 0; k < d; ++k)
            h(i, k) += shared_sigma * g(shared_rng) + view_sigma * g(view_rng);
    }
    return h;
}

}  // namespace utto::testing

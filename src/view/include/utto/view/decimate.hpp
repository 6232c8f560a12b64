#pragma once
// Vertex clustering for the page: the scene's vertices are grouped on a cubic grid whose cell is
// the smallest (found by bisection) that leaves at most `max_vertices` groups; each group keeps
// the one original vertex nearest its mean, so every per-vertex attribute stays a real value.

#include <cstdint>
#include <vector>

#include "utto/core/types.hpp"

namespace utto::view {

struct Decimation {
    std::vector<int32_t> kept;  ///< original index of each page vertex, ascending
    core::Faces3i faces;        ///< triangles over page vertices, no degenerate or repeated ones
    double cell = 0.0;          ///< grid cell in metres (0: nothing was decimated)
};

/// Keeps every vertex when there are at most `max_vertices` (max_vertices >= 1).
Decimation DecimateForPage(const core::Points3f& positions, const core::Faces3i& faces,
                           int64_t max_vertices);

}  // namespace utto::view

#pragma once
// Geometry-preserving mesh clean-up steps that work on utto::Scene directly.

#include <Eigen/Geometry>
#include <cstdint>

#include "utto/core/types.hpp"

namespace utto::recon {

struct ComponentSummary {
    int64_t components_dropped = 0, triangles_dropped = 0, vertices_dropped = 0;
};

/// Drops connected components (triangles sharing a vertex) with fewer than `min_triangles`
/// triangles, then removes vertices no triangle references (normals and scalars follow).
ComponentSummary RemoveSmallComponents(core::Scene& mesh, int64_t min_triangles);

/// Maps positions (and normals, rotated) by the rigid `transform` in place.
void TransformRigid(core::Scene& mesh, const Eigen::Isometry3d& transform);

/// Maps points by the rigid `transform` in place (TransformRigid's positions, for point sets
/// that are not a Scene, e.g. labelled vertices).
void TransformPoints(core::Points3f& points, const Eigen::Isometry3d& transform);

}  // namespace utto::recon

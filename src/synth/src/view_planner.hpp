#pragma once
// How well a depth view constrains point-to-plane tracking, for choosing where a careful
// operator points the sensor: the smallest eigenvalue of the 6x6 point-to-plane information
// matrix of a low-resolution rendering (rotations scaled to lengths at the mean lever arm), per
// ray. A bare wall, a floor with a table top or a wall/floor pair score 0.

#include <Eigen/Geometry>

#include "utto/synth/depth_renderer.hpp"

namespace utto::synth::detail {

/// Observability of the view from `camera_to_world` (OpenCV axes) with the default camera's
/// field of view, depth limited to `max_depth` metres; in [0, 1], larger is better constrained.
double ViewObservability(const DepthRenderer& renderer, const Eigen::Isometry3d& camera_to_world,
                         double max_depth);

}  // namespace utto::synth::detail

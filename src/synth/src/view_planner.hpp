#pragma once
// How well a depth view constrains point-to-plane tracking, for choosing where a careful
// operator points the sensor: the smallest eigenvalue of the 6x6 point-to-plane information
// matrix of a low-resolution rendering (rotations scaled to lengths at the mean lever arm), per
// ray. A bare wall, a floor with a table top or a wall/floor pair score 0.

#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "utto/render/depth_renderer.hpp"

namespace utto::synth::detail {

/// Per-ray observabilities of a view (0 = unconstrained; larger is better constrained).
struct ViewScore {
    double all = 0.0;     ///< smallest eigenvalue: the worst direction of all six
    double motion = 0.0;  ///< a translation along the direction of travel, the rest free
    double near = 0.0;    ///< share of the rays that hit within kNearDepth (1 m)
};

/// Closer than this, a view is a close-up: large image motion per frame, few surfaces, and
/// repetitive structure (curtain folds, shelf boards) that ICP can match one period off.
inline constexpr double kNearDepth = 1.0;

/// Observability of the view from `camera_to_world` (OpenCV axes) with the default camera's
/// field of view, depth limited to `max_depth` metres; `motion` is the direction of travel in
/// camera axes (zero: `motion` = `all`). A walk along a bare wall scores `motion` ~ 0.
/// `world_points`, when given, receives the world positions of the rendering's valid pixels.
ViewScore ViewObservability(const render::DepthRenderer& renderer,
                            const Eigen::Isometry3d& camera_to_world, double max_depth,
                            const Eigen::Vector3d& motion = Eigen::Vector3d::Zero(),
                            std::vector<Eigen::Vector3d>* world_points = nullptr);

/// The view direction of each knot of a scan, among n_yaw x n_pitch candidates (candidate j has
/// yaw index j / n_pitch and pitch index j % n_pitch; a knot moves at most `max_yaw_steps` in yaw
/// and one in pitch from the last, and the first `still_knots` keep the first knot's view).
/// obs[k * C + j] is candidate j's saturated observability at knot k and cells[k * C + j] the
/// sorted coverage cells it sees; with `yaw_wraps` the yaw candidates go round the full circle
/// (index n_yaw - 1 neighbours 0). A backward dynamic programme gives each candidate the best
/// observability it can still reach, each knot weighted `knot_weight` (its share of a second;
/// a knot below 1 counts five times its shortfall); a forward pass takes, among the reachable
/// candidates within a slack (also per second) of the best reachable observability, the largest
/// such value plus a weight x its share of cells seen for the first time. Returns the chosen
/// candidate per knot.
std::vector<size_t> PlanKnots(const std::vector<double>& obs,
                              const std::vector<std::vector<int64_t>>& cells, size_t knots,
                              int n_yaw, int n_pitch, bool yaw_wraps = false, int max_yaw_steps = 4,
                              double knot_weight = 1.0, size_t still_knots = 0);

}  // namespace utto::synth::detail

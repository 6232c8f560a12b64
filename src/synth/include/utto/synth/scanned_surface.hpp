#pragma once
// The part of a room's reference mesh that one scan actually saw: the reference for scoring the
// completeness of a reconstruction *of that scan* (the protocol of SLAM evaluations on synthetic
// rooms, which cull the ground-truth mesh to what the frames observed, and the analogue of
// ScanNet's reference meshes, which are themselves reconstructions of the scan). The mesh is
// first split until no edge is longer than `max_edge_m`; a piece is kept when its centroid is seen
// by at least one frame: inside the image, at a depth within the sensor's range, not hidden
// (the frame's ideal rendering hits it there), and at most `max_incidence_deg` from the normal.

#include <Eigen/Geometry>
#include <vector>

#include "utto/core/types.hpp"
#include "utto/render/camera.hpp"

namespace utto::synth {

struct ScannedOptions {
    double max_edge_m = 0.05;  ///< pieces no longer than this on any edge (m), > 0
    double min_depth_m = 0.4;  ///< the sensor's range (m), 0 <= min < max
    double max_depth_m = 4.5;
    double max_incidence_deg = 85.0;      ///< grazing views beyond this return nothing, in (0, 90]
    double occlusion_tolerance_m = 0.02;  ///< the rendering may be this much closer (m), > 0
    int render_width = 320;  ///< visibility is rendered at this resolution (aspect kept)
    /// Throws ConfigError naming the field and the bound.
    void Validate() const;
};

/// The seen pieces of `mesh` from the camera-to-world `poses` (OpenCV axes) with `camera`:
/// a mesh whose vertices carry `mesh`'s per-vertex scalars (interpolated, or the face's value
/// where the face has a scalar of the same name, so that labels stay exact) and whose faces keep
/// the face scalars. Throws Error when `mesh` has no faces.
core::Scene ScannedSurface(const core::Scene& mesh, const std::vector<Eigen::Isometry3d>& poses,
                           const render::PinholeIntrinsics& camera,
                           const ScannedOptions& options = {});

}  // namespace utto::synth

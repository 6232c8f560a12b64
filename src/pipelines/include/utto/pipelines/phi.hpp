#pragma once
// Per-vertex image features phi_v (docs/method.md §2.3): R depth renderings of the scene from
// viewpoints inside it, colourised with the fixed turbo colormap, encoded by a frozen image
// encoder and back-projected to the vertices each view sees (z-buffer test), averaged over views.
//
// Viewpoints: a ring around the centroid of the vertices (x, y), at `height_m` above the lowest
// vertex (clamped into the scene's z range), radius `ring_fraction` times the smaller half extent
// of the x-y bounding box. View i looks outward at yaw 2 pi i / R; even views pitch down by
// `pitch_down_deg`, odd views up by `pitch_up_deg` so floor and ceiling are both seen. Each
// camera is pulled inwards along the ray from the centre until it is at least `clearance_m` from
// any surface (mesh: Embree ray cast; point cloud: nearest point).
// Depth: meshes are ray cast with Embree (utto::synth::DepthRenderer); point clouds without
// faces are splatted into a z-buffer as discs of radius `splat_radius_m` (0 = 1.5 x the median
// nearest-neighbour spacing).

#include <Eigen/Geometry>
#include <cstdint>
#include <nlohmann/json_fwd.hpp>
#include <vector>

#include "utto/core/types.hpp"
#include "utto/models/image_encoder.hpp"
#include "utto/render/camera.hpp"

namespace utto::pipelines {

struct PhiOptions {
    int views = 12;                     ///< R
    int width = 320;                    ///< rendering width, pixels
    int height = 240;                   ///< rendering height, pixels
    double hfov_deg = 90.0;             ///< horizontal field of view
    double height_m = 1.4;              ///< camera height above the lowest vertex
    double ring_fraction = 0.25;        ///< ring radius / smaller half extent of the x-y box
    double pitch_down_deg = 30.0;       ///< even views
    double pitch_up_deg = 15.0;         ///< odd views
    double clearance_m = 0.3;           ///< minimum distance of a camera to the geometry
    double near_m = 0.0;                ///< turbo colormap range: depth near_m -> 0
    double far_m = 8.0;                 ///< depth far_m -> 1 (clamped beyond)
    double max_depth_m = 20.0;          ///< rendering range
    double depth_tolerance_m = 0.02;    ///< visibility: |z - rendered| <= tol + rel * z ...
    double depth_tolerance_rel = 0.01;  ///< ... at the vertex's pixel or one of its 8 neighbours
    double splat_radius_m =
        0.0;  ///< point clouds: disc radius; 0 = 1.5 x the median neighbour spacing
    /// Throws ConfigError naming the field and its bound.
    void Validate() const;
    /// The fields under their names, for run records.
    [[nodiscard]] nlohmann::json ToJson() const;
    /// Intrinsics of the renderings (principal point at the image centre).
    [[nodiscard]] render::PinholeIntrinsics Intrinsics() const;
};

/// What ComputeVertexFeatures did.
struct PhiResult {
    core::MatrixXfR phi;                    ///< V x e; all-zero rows for unseen vertices
    std::vector<Eigen::Isometry3d> poses;   ///< camera-to-world (OpenCV axes), one per view
    std::vector<int64_t> visible_per_view;  ///< vertices passing the z-buffer test per view
    int64_t seen_vertices = 0;              ///< vertices seen in at least one view
    double splat_radius_m = 0.0;            ///< the disc radius used (point clouds only)
    double render_seconds = 0.0;
    double encode_seconds = 0.0;
    double backproject_seconds = 0.0;
};

/// The R camera-to-world poses described in the header comment.
std::vector<Eigen::Isometry3d> PlanPhiViews(const core::Scene& scene, const PhiOptions& options);

/// phi from the given views (poses as from PlanPhiViews, or any other).
PhiResult ComputeVertexFeaturesFromViews(const core::Scene& scene,
                                         const models::ImageEncoder& encoder,
                                         const PhiOptions& options,
                                         const std::vector<Eigen::Isometry3d>& poses);

/// phi from the planned views; deterministic for the same scene, encoder and options.
PhiResult ComputeVertexFeatures(const core::Scene& scene, const models::ImageEncoder& encoder,
                                const PhiOptions& options = {});

/// Renders one view's depth (row-major, metres; 0 = no surface) as ComputeVertexFeatures does.
std::vector<float> RenderPhiDepth(const core::Scene& scene, const PhiOptions& options,
                                  const Eigen::Isometry3d& pose, double splat_radius_m);

}  // namespace utto::pipelines

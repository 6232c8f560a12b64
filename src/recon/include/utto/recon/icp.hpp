#pragma once
// Projective point-to-plane ICP of a frame's surface pyramid against the ray-cast model pyramid
// (KinectFusion, docs/method.md §1.1), coarse to fine, Gauss-Newton on a 6x6 system reduced with
// TBB.

#include <Eigen/Geometry>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "utto/recon/camera.hpp"
#include "utto/recon/surface_maps.hpp"

namespace utto::recon {

struct IcpConfig {
    std::vector<int> iterations = {6, 6, 10};  ///< per pyramid level, finest first
    double max_distance = 0.15;                ///< association gate (m) at the coarsest level
    double min_distance = 0.03;                ///< association gate (m) at the finest level
    double max_normal_angle_deg = 60.0;        ///< frame/model normal compatibility
    double huber_delta = 0.01;                 ///< robust weight on point-to-plane residuals (m)
    double min_inlier_fraction = 0.05;         ///< of valid frame pixels, else tracking failed
    /// Degeneracy guard: directions of the 6x6 system (rotations scaled to metres at the mean
    /// lever arm) whose eigenvalue is below this fraction of the largest get no update, so they
    /// keep the prediction (a lone wall cannot slide the camera along itself). 0 = off. With the
    /// model's normals from the TSDF gradient, well-constrained SynthRooms views sit at 0.01-0.03
    /// and a wall-and-floor slide at 0.002-0.005 (with the vertex map's normals both read ~0.017:
    /// the quantisation steps in them faked a constraint).
    double degeneracy_ratio = 0.005;
    /// Depth-dependent weights (structured-light noise grows with z^2): residuals of a point at
    /// depth z > this are scaled by (z / this)^-2 before the Huber weight. 0 = off.
    double depth_weight_reference = 1.5;
    double max_step_translation = 0.15;   ///< m; a larger motion from the last pose fails
    double max_step_rotation_deg = 20.0;  ///< likewise for the rotation
    double convergence_step = 1e-5;       ///< stop a level when the update is this small

    /// Throws ConfigError naming the field and bound.
    void Validate() const;
    /// The fields for run records.
    [[nodiscard]] nlohmann::json ToJson() const;
};

/// The outcome of one frame-to-model alignment.
struct IcpSummary {
    bool success = false;
    int iterations = 0;
    int64_t inliers = 0;            ///< correspondences at the last finest iteration
    int64_t valid_pixels = 0;       ///< valid frame pixels at the finest level
    double rmse = 0;                ///< point-to-plane residual RMS (m)
    int degenerate_directions = 0;  ///< directions held at the prediction in the last update
    double min_eigen_ratio = 0;     ///< smallest / largest normalised eigenvalue, last update
    std::string message;

    /// "ok, 19 iterations, 12034/15000 inliers, rmse 3.1 mm" or the failure reason.
    [[nodiscard]] std::string BriefReport() const;
};

/// Aligns `frame` (camera-frame surface pyramid, finest first) to `model` (world-frame pyramid
/// ray-cast from `model_pose` with intrinsics `k`, same sizes), starting at `initial`
/// (camera-to-world). The result must stay within max_step_* of `model_pose` (the last tracked
/// pose). Returns the refined camera-to-world pose; on failure returns `initial`.
Eigen::Isometry3d AlignPointToPlane(const std::vector<SurfaceMap>& frame,
                                    const std::vector<SurfaceMap>& model, const Intrinsics& k,
                                    const Eigen::Isometry3d& model_pose,
                                    const Eigen::Isometry3d& initial, const IcpConfig& config,
                                    IcpSummary& summary);

}  // namespace utto::recon

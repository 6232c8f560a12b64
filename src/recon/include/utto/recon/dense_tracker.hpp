#pragma once
// Frame-to-model depth odometry with a live TSDF (KinectFusion; docs/method.md §1.1): each frame is
// aligned by coarse-to-fine point-to-plane ICP to the surface ray-cast at the previous pose,
// starting from a constant-velocity prediction, then fused into the TSDF. Depth in, poses out:
// the tracker has no access to any ground truth.

#include <Eigen/Geometry>
#include <memory>
#include <nlohmann/json_fwd.hpp>
#include <vector>

#include "utto/recon/camera.hpp"
#include "utto/recon/icp.hpp"
#include "utto/recon/surface_maps.hpp"
#include "utto/recon/tsdf_volume.hpp"

namespace utto::recon {

struct TrackerConfig {
    TsdfConfig tsdf;
    IcpConfig icp;
    int max_tracking_width = 320;       ///< tracking runs on the first pyramid level this narrow
    bool constant_velocity = true;      ///< predict each pose from the last two (else: last pose)
    int bilateral_radius = 2;           ///< bilateral filter on the tracking depth; 0 = off
    double max_velocity_change = 0.05;  ///< m per frame between the predicted and tracked step
    double max_angular_velocity_change_deg = 5.0;  ///< likewise for the rotation
    /// When > 0, the velocity that predicts the next pose moves towards each tracked step by at
    /// most this (m per frame): one wrong fit (a released hold, a slide along a plane) shifts it
    /// by this at most instead of becoming the motion of the frames after it, which the
    /// directions held at the prediction would keep. 0 (the default) = the velocity is the last
    /// step. SynthRooms walks change their velocity by at most 0.83 cm a frame (seeds 0-16 of the
    /// 1000-frame walks); docs/reconstruction.md has what 1 cm and 1.5 deg did on them.
    double velocity_update_limit = 0.0;
    /// Likewise for the rotation step (deg per frame; 0 = unlimited). The walks: at most 1.07.
    double angular_velocity_update_limit_deg = 0.0;
    /// A frame whose guarded fit (some direction held at the prediction) leaves an rmse above this
    /// times that of the last frame tracked without a hold is re-aligned without the guard, and
    /// that fit kept if its rmse is lower: a hold the data contradicts (a corner seen at a grazing
    /// angle reads as degenerate) must not last. 0 = never.
    double hold_release_rmse = 1.1;
    /// A fit whose translation departs from the constant-velocity prediction by more than this
    /// (m) is aligned again from the last pose and the fit with the lower rmse kept (a repeating
    /// structure has basins a period apart). 0 = never. SynthRooms scans at <= 15 Hz depart
    /// 0.1 cm (median) and 0.9 cm (99th percentile) from the prediction.
    double restart_jump = 0.02;
    /// After lost frames, also try the last tracked pose (the camera stood still) besides the
    /// constant-velocity prediction, accept a step that is plausible from either, and restart the
    /// velocity from the mean motion over the gap. Without it a wrong velocity at the loss carries
    /// the prediction away and every later fit reads as an implausible change of velocity.
    bool reacquire = true;

    /// Throws ConfigError naming the field and bound.
    void Validate() const;
    /// The fields for run records (tsdf and icp nested).
    [[nodiscard]] nlohmann::json ToJson() const;
};

/// What happened to one frame.
struct FrameResult {
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  ///< camera-to-world
    bool tracked = false;     ///< ICP succeeded (the first frame counts as tracked)
    bool integrated = false;  ///< fused into the TSDF
    /// The step departed from the velocity by more than the update limits: the velocity
    /// followed it by the limits only.
    bool velocity_limited = false;
    IcpSummary icp;
    double seconds_track = 0, seconds_integrate = 0, seconds_raycast = 0;
};

class DenseTracker {
  public:
    DenseTracker(const TrackerConfig& config, const Intrinsics& intrinsics);

    /// Tracks and fuses the next depth frame (metres, size of the intrinsics).
    FrameResult Process(const DepthImage& depth);

    [[nodiscard]] const TsdfVolume& volume() const { return volume_; }
    [[nodiscard]] int tracking_level() const { return base_level_; }

  private:
    std::vector<DepthImage> TrackingDepthPyramid(const DepthImage& depth) const;

    TrackerConfig config_;
    Intrinsics k_;
    Intrinsics k_track_;
    int base_level_ = 0;
    TsdfVolume volume_;
    std::vector<SurfaceMap> model_;
    Eigen::Isometry3d model_pose_ = Eigen::Isometry3d::Identity();
    std::vector<Eigen::Isometry3d> history_;
    int lost_ = 0;            ///< consecutive frames that failed to track
    double free_rmse_ = 0.0;  ///< ICP rmse of the last frame tracked without a held direction
};

}  // namespace utto::recon

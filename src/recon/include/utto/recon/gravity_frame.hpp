#pragma once
// A gravity-aligned world frame for a reconstruction, from its geometry alone.
//
// Tracking starts in the first camera's frame (x right, y down, z forward), but everything after
// `utto reconstruct` (segmentation's height and normal descriptors, yaw augmentations about Z,
// top views, navigation goals) expects the world of docs/method.md §0.1: Z up, the floor at z = 0,
// as ScanNet's axis-aligned scenes. Depth alone gives it:
//   - up: the dominant orientation of the mesh's horizontal surfaces (floor, table tops, seats,
//     ceiling: all share one normal axis), sought within a cone about the cameras' mean up
//     (-y of each camera; a robot's or a hand-held camera's roll and pitch average out);
//   - height: the floor, the lowest horizontal level below the cameras that holds a good share of
//     the horizontal area below them;
//   - yaw: walls along X and Y (the Manhattan direction nearest the first camera's right);
//   - x, y: the first camera's position.
// Whatever cannot be found falls back to the cameras (and says so): no horizontal surface keeps
// the cameras' mean up, no floor keeps the first camera at z = 0, no walls keep the first
// camera's right as X.

#include <Eigen/Geometry>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "utto/core/types.hpp"

namespace utto::recon {

struct GravityFrameConfig {
    double search_cone_deg =
        40.0;  ///< horizontal normals sought within this of the cameras' mean up
    double horizontal_tolerance_deg = 5.0;  ///< a face this close to the up axis is horizontal
    double wall_tolerance_deg = 10.0;       ///< a face this close to vertical is a wall
    double min_horizontal_fraction = 0.05;  ///< of the mesh's area, else the cameras' up is kept
    double min_wall_fraction = 0.05;     ///< of the mesh's area, else the first camera's right is X
    double min_wall_agreement = 0.3;     ///< |mean of exp(4i theta)| over wall area, else likewise
    double level_bin_m = 0.02;           ///< height histogram of the horizontal faces
    double floor_share = 0.2;            ///< of the largest level below the cameras
    double floor_below_cameras_m = 0.3;  ///< a floor lies at least this far below every camera

    /// Throws ConfigError naming the field and the bound.
    void Validate() const;
    /// The fields for run records.
    [[nodiscard]] nlohmann::json ToJson() const;
};

struct GravityFrame {
    /// Maps the reconstruction's coordinates (the first camera's frame) into the gravity frame.
    Eigen::Isometry3d world_from_input = Eigen::Isometry3d::Identity();
    bool up_from_surfaces = false;  ///< false: the cameras' mean up
    bool floor_found = false;       ///< false: z = 0 at the first camera
    bool yaw_from_walls = false;    ///< false: X along the first camera's right
    double up_correction_deg = 0;   ///< angle between the cameras' mean up and the up chosen
    double total_area_m2 = 0;
    double horizontal_area_m2 = 0;  ///< within horizontal_tolerance_deg of the up chosen
    double floor_area_m2 = 0;
    double wall_area_m2 = 0;
    double wall_agreement = 0;         ///< |mean of exp(4i theta)|: 1 for walls at right angles
    double first_camera_height_m = 0;  ///< above the floor (0 without one)
    /// What was found and what each axis came from, in words, for run records (without the
    /// matrix).
    [[nodiscard]] nlohmann::json ToJson() const;
};

/// The gravity frame of `mesh` (faces required; a point cloud gives the cameras' frame) scanned
/// from `camera_poses` (camera-to-world in the mesh's frame, OpenCV axes; the first defines x, y
/// and the fall-backs). Deterministic: sums run in face order.
GravityFrame EstimateGravityFrame(const core::Scene& mesh,
                                  const std::vector<Eigen::Isometry3d>& camera_poses,
                                  const GravityFrameConfig& config = {});

}  // namespace utto::recon

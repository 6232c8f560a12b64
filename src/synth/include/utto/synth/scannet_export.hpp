#pragma once
// The ScanNet export layout for a synthetic scene SCENE (= SceneName(seed), "synth_000007"):
//   SCENE/depth/N.png                    uint16 depth, millimetres, 0 = invalid
//   SCENE/pose/N.txt                     4x4 camera-to-world (OpenCV axes), row-major text
//   SCENE/intrinsic/intrinsic_depth.txt  4x4 [fx 0 cx 0; 0 fy cy 0; 0 0 1 0; 0 0 0 1]
//   SCENE/SCENE_gt.ply                   reference mesh, per-vertex int "label" (NYU40), "instance"
//   SCENE/scene.json                     seed, room type, objects, sensor and noise parameters
// No colour anywhere; every file is a pure function of the seed and the options.

#include <Eigen/Geometry>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "utto/render/camera.hpp"
#include "utto/synth/room.hpp"
#include "utto/synth/sensor_noise.hpp"
#include "utto/synth/trajectory.hpp"

namespace utto::synth {

/// "synth_" followed by the seed with at least six digits.
std::string SceneName(uint64_t seed);

/// Pose file text: four lines of four numbers.
std::string FormatPose(const Eigen::Isometry3d& camera_to_world);
/// intrinsic_depth.txt text.
std::string FormatIntrinsic(const render::PinholeIntrinsics& intrinsics);

/// Reads a 4x4 pose text file; throws FileError on a malformed or non-rigid matrix.
Eigen::Isometry3d ReadPoseText(const std::string& path);
/// Reads intrinsic_depth.txt; width and height are not in the file and are passed in.
render::PinholeIntrinsics ReadIntrinsicText(const std::string& path, int width, int height);

/// scene.json: seed, room, objects, camera, noise, trajectory summary and per-frame timestamps.
nlohmann::json SceneDescription(const Room& room, const Trajectory& trajectory,
                                const render::PinholeIntrinsics& intrinsics,
                                const SensorNoise& noise);

}  // namespace utto::synth

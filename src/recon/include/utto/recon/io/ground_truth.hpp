#pragma once
// Ground-truth camera poses, for evaluation only. The reconstruction never calls this: it is given
// a DepthSequence, which carries no poses.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "utto/recon/io/depth_sequence.hpp"

namespace utto::recon::io {

/// One camera-to-world pose per frame of `sequence` (nullopt where the dataset has none or marks it
/// invalid). TUM poses are associated to depth timestamps (nearest, at most 20 ms apart).
/// Throws FileError when the format's ground-truth file is missing or malformed.
std::vector<std::optional<Eigen::Matrix4d>> ReadGroundTruth(const DepthSequence& sequence);

/// The poses of a TUM trajectory file (`timestamp tx ty tz qx qy qz qw` per line; '#' and blank
/// lines skipped) as (timestamp, camera-to-world) in file order: a dataset's groundtruth.txt or
/// `utto reconstruct`'s trajectory.txt. Throws FileError naming the file and the malformed line.
std::vector<std::pair<double, Eigen::Matrix4d>> ReadTumTrajectory(const std::string& path);

/// The ground-truth file(s) ReadGroundTruth reads for `sequence` (for provenance).
std::vector<std::string> GroundTruthFiles(const DepthSequence& sequence);

}  // namespace utto::recon::io

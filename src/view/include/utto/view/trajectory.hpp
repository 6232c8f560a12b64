#pragma once
// Camera positions of a TUM trajectory file (`timestamp tx ty tz qx qy qz qw` per line).

#include <Eigen/Core>
#include <string>
#include <vector>

namespace utto::view {

/// The positions of a trajectory.txt in file order; '#' lines and blank lines are skipped.
/// Throws FileError naming the file and the line of a malformed pose.
std::vector<Eigen::Vector3f> ReadTumPositions(const std::string& path);

}  // namespace utto::view

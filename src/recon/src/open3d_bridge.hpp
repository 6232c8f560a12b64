#pragma once
// Internal: the boundary of libutto_recon_open3d, the shared object that holds the code handing
// Eigen objects to Open3D. Open3D 0.16 is built for baseline x86-64 (16-byte Eigen alignment), so
// that code is compiled the same way, and only the symbols declared here (plus FragmentConfig's
// and PoseGraphSummary's members) leave the object: its Eigen and Open3D inline instantiations
// stay local to it and are never merged with the rest of utto's, which is built for the host.
// Nothing that crosses is an Eigen type: points as plain float rows, poses as plain arrays.

#include <array>
#include <cstdint>
#include <vector>

#include "utto/recon/fragment_registration.hpp"

namespace utto::recon::open3d_bridge {

/// A fragment surface: `rows` points of x, y, z floats; normals the same or nullptr.
struct Cloud {
    const float* positions = nullptr;
    const float* normals = nullptr;
    int64_t rows = 0;
};

/// A 4x4 world-from-fragment pose, column-major.
using Pose = std::array<double, 16>;

/// OptimiseFragmentPoses (fragment_registration.hpp) on plain arrays.
std::vector<Pose> OptimiseFragmentPoses(const std::vector<Cloud>& clouds,
                                        const std::vector<Pose>& initial,
                                        const FragmentConfig& config, PoseGraphSummary& summary);

}  // namespace utto::recon::open3d_bridge

#pragma once
// Internal: the boundary of libutto_open3d.so, the plugin module that holds the code handing data
// to Open3D (fragment registration and the pose graph, fragment_registration.cpp; marching cubes
// and mesh clean-up, open3d_mesh.cpp). The rest of utto reaches it only through this table,
// loaded on first use (open3d_loader.cpp), so commands that never register fragments or extract a
// mesh never load Open3D.
//
// Open3D 0.16 is built for baseline x86-64 (16-byte Eigen alignment), so the module is compiled
// the same way and keeps every symbol but its entry point local: its Eigen and Open3D inline
// instantiations are never merged with the rest of utto's, which is built for the host. Nothing
// that crosses is an Eigen type: points as plain float rows, poses as plain arrays.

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

/// A sparse TSDF volume: blocks of block_size^3 voxels, each voxel a (tsdf, weight) float pair in
/// x-fastest order; block b has integer key keys[3b..3b+2] and its voxels at voxels[b].
struct TsdfBlocks {
    int block_size = 0;
    double voxel_size = 0.0;
    double truncation = 0.0;
    std::vector<int32_t> keys;
    std::vector<const float*> voxels;
};

/// A triangle mesh: rows of x, y, z (positions, normals) and of three vertex indices.
struct Mesh {
    std::vector<float> positions;
    std::vector<float> normals;
    std::vector<int32_t> triangles;
};

/// Bumped whenever the table or the types that cross it change.
inline constexpr int kAbi = 2;

struct Plugin {
    int abi = kAbi;
    /// OptimiseFragmentPoses (fragment_registration.hpp) on plain arrays.
    std::vector<Pose> (*optimise_fragment_poses)(const std::vector<Cloud>& clouds,
                                                 const std::vector<Pose>& initial,
                                                 const FragmentConfig& config,
                                                 PoseGraphSummary& summary);
    /// Open3D's marching cubes on the blocks, then: vertices closer than merge_distance (metres,
    /// 0 = none) merged, degenerate triangles and unreferenced vertices removed, Taubin smoothing
    /// for taubin_iterations (0 = none), vertex normals.
    Mesh (*extract_mesh)(const TsdfBlocks& volume, double merge_distance, int taubin_iterations);
};

/// The loaded module's table (open3d_loader.cpp); throws FileError when it cannot be loaded.
const Plugin& Load();

// Inside the module only (fragment_registration.cpp, open3d_mesh.cpp); the host calls them
// through Load().
std::vector<Pose> OptimiseFragmentPoses(const std::vector<Cloud>& clouds,
                                        const std::vector<Pose>& initial,
                                        const FragmentConfig& config, PoseGraphSummary& summary);
Mesh ExtractMesh(const TsdfBlocks& volume, double merge_distance, int taubin_iterations);

}  // namespace utto::recon::open3d_bridge

/// The module's one exported symbol.
extern "C" const utto::recon::open3d_bridge::Plugin* utto_open3d_plugin_v1();

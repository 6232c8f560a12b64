#pragma once
// Voxelisation of a point set on a regular grid (the built-in backbone's 2 cm input grid):
// positions and normals averaged per occupied voxel, every input point mapped to its voxel.

#include <cstdint>
#include <vector>

#include "utto/core/types.hpp"

namespace utto::models {

struct VoxelGrid {
    float voxel_size = 0.02f;
    core::Points3f centroids;          ///< N x 3 mean position of the points in each voxel
    core::Points3f normals;            ///< N x 3 mean normal, normalised (zero when they cancel)
    std::vector<int32_t> counts;       ///< points per voxel
    std::vector<int32_t> point_voxel;  ///< voxel index of every input point
    [[nodiscard]] int64_t NumVoxels() const { return centroids.rows(); }
};

/// Voxelises `positions` (with `normals`, same rows) at `voxel_size` > 0. Voxels are ordered by
/// their integer cell (x, then y, then z, ascending), so the result is deterministic.
VoxelGrid Voxelize(const core::Points3f& positions, const core::Points3f& normals,
                   float voxel_size);

/// Packs an integer cell (each coordinate within +-2^20) into one 64-bit key, ordered by x, y, z.
inline uint64_t PackCell(int64_t x, int64_t y, int64_t z) {
    constexpr int64_t kOff = int64_t{1} << 20;
    return (static_cast<uint64_t>(x + kOff) << 42) | (static_cast<uint64_t>(y + kOff) << 21) |
           static_cast<uint64_t>(z + kOff);
}

}  // namespace utto::models

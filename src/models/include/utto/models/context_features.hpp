#pragma once
// Object context of a voxel grid (the built-in backbone's long-range input; geometry only, Z up).
// A per-voxel descriptor of radius <= 0.8 m cannot tell a bed from a table or a cabinet front from
// a wall; what tells them apart is the object a voxel belongs to. Two levels:
//  - patches: a graph-based segmentation (Felzenszwalb and Huttenlocher's criterion, the one
//    ScanNet's annotation segments are made with) of the voxels' k-NN graph, edge weight
//    1 - |n_i . n_j|: planar and smoothly curved pieces of surface. Patches that are floor-,
//    wall- or ceiling-like by size and orientation (and, for walls, with nothing behind them)
//    are the room's structure.
//  - objects: connected components of the voxels outside the structure (links no longer than
//    `link_voxels` voxel sizes): furniture and clutter, each with its own statistics.
// Density: the spacing is the median distance from a voxel to its nearest (at least the voxel
// size); graph edges reach max(link_voxels voxel sizes, 1.5 spacings) and each voxel stands for
// spacing^2 of surface, so a mesh with vertices 10 cm apart is described as its dense scan is.
// Per voxel (kContextFeatures columns): its patch's log area (m^2), mean |n_z|, lowest and
// highest point above the floor, horizontal extents (major, minor), scattering, wall flag,
// floor/ceiling flag; its object's log area, lowest and highest point above the floor, horizontal
// extents, share of horizontal surface, the voxel's relative height within the object; and the
// horizontal distance to the nearest wall voxel (capped). Structure voxels take their patch's
// statistics as their object's.

#include <cstdint>
#include <vector>

#include "utto/core/knn.hpp"
#include "utto/core/types.hpp"
#include "utto/models/voxel_grid.hpp"

namespace utto::models {

inline constexpr int kContextFeatures = 17;

struct ContextOptions {
    int k = 8;                      ///< neighbours per voxel in the segmentation graph, >= 2
    float threshold = 0.02f;        ///< Felzenszwalb's k: larger gives larger patches, > 0
    int min_patch_voxels = 25;      ///< patches smaller than this merge into a neighbour, >= 1
    float link_voxels = 3.0f;       ///< longest graph edge on dense input, in voxel sizes, > 1
    float structure_extent = 1.0f;  ///< metres a floor / wall / ceiling patch spans at least
    float wall_height = 1.5f;       ///< metres above the floor a ceiling patch lies at least
    float wall_rise = 0.5f;  ///< metres a wall patch rises at least (furniture may hide the rest)
    /// A wall has nothing behind it: at most 2% of its voxels' count (and at least 10) of the
    /// scene's voxels lie farther than this (metres) beyond its plane, within its span, on its
    /// emptier side. A cabinet's or wardrobe's front has the wall behind it.
    float wall_clearance = 0.3f;
    float max_wall_distance = 3.0f;  ///< cap of the distance-to-wall feature, metres
    void Validate() const;           ///< throws ConfigError naming the field and the bound
};

/// The patch of every voxel (ids 0.., numbered by their first voxel), from the voxels' centroids
/// and unit normals (a zero normal joins nothing by orientation). Deterministic.
std::vector<int32_t> SegmentPatches(const VoxelGrid& grid, const core::Points3f& normals,
                                    const ContextOptions& options);

/// N x kContextFeatures context features; `z_floor` is the floor's height (the descriptors' low
/// z percentile), `z_top` the top's. Deterministic. `centroid_tree`: a kd-tree of
/// grid.centroids the caller already has (the segmentation graph's k-NN is searched in it), or
/// null.
core::MatrixXfR ComputeContextFeatures(const VoxelGrid& grid, const core::Points3f& normals,
                                       float z_floor, float z_top, const ContextOptions& options,
                                       const core::KdTree* centroid_tree = nullptr);

}  // namespace utto::models

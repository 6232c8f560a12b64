#pragma once
// Multi-scale geometric descriptors of a voxel grid (the built-in backbone's input; geometry
// only). At each scale r the grid is pooled into cells of size 2r/3 and every voxel sees the
// moments of the 3 x 3 x 3 cells around its own (a neighbourhood of about radius r). Per scale:
// linearity, planarity, scattering (PCA eigenvalues l1 >= l2 >= l3), |z| of the PCA normal, mean
// |n_z| of the normals, log relative density, height range / r, (mean z - z) / r, horizontal
// centroid offset / r, sqrt(l1) / r. Global: |n_z|, height above the floor (a low percentile of
// z; Z is up), depth below the top (a high percentile), relative height. Optionally the object
// context of context_features.hpp after those. Not exactly invariant
// to scale (heights are absolute) on purpose: test-time views average that out.

#include <Eigen/Core>
#include <vector>

#include "utto/core/types.hpp"
#include "utto/models/context_features.hpp"
#include "utto/models/voxel_grid.hpp"

namespace utto::models {

/// Which normals the |n_z| features read: the grid's (averaged from the input's), or normals the
/// descriptors estimate from the voxel centroids alone (PCA of each voxel's `normal_k` nearest),
/// so that a mesh and the point cloud of its vertices are described alike.
enum class DescriptorNormals { kInput, kEstimated };

struct DescriptorOptions {
    std::vector<float> radii{0.05f, 0.1f, 0.2f, 0.4f, 0.8f};  ///< scales in metres, each > 0
    DescriptorNormals normals = DescriptorNormals::kInput;
    int normal_k = 16;               ///< voxels per PCA fit when the normals are estimated, >= 3
    float floor_percentile = 0.02f;  ///< z percentile taken as the floor, in [0, 0.5)
    float top_percentile = 0.98f;    ///< z percentile taken as the top, in (0.5, 1]
    /// Append the object context (context_features.hpp, kContextFeatures columns) after the
    /// global features, computed from the same normals.
    bool context = false;
    ContextOptions context_options{};
    void Validate() const;  ///< throws ConfigError naming the field and the bound
};

/// Features per scale and global features.
inline constexpr int kFeaturesPerScale = 10;
inline constexpr int kGlobalFeatures = 4;

/// Descriptor dimension for `options`.
int DescriptorDim(const DescriptorOptions& options);

/// N x DescriptorDim descriptors of the grid's voxels (deterministic).
core::MatrixXfR ComputeDescriptors(const VoxelGrid& grid, const DescriptorOptions& options);

/// Linearity, planarity, scattering and |z| of the smallest-eigenvalue axis of a covariance.
Eigen::Vector4f EigenFeatures(const Eigen::Matrix3d& covariance);

}  // namespace utto::models

#pragma once
// Marching cubes on the TSDF and geometry-preserving clean-up (docs/method.md §1.6), through
// Open3D's legacy ScalableTSDFVolume::ExtractTriangleMesh and TriangleMesh filters.

#include <nlohmann/json_fwd.hpp>

#include "utto/core/types.hpp"
#include "utto/recon/tsdf_volume.hpp"

namespace utto::recon {

struct MeshCleanupConfig {
    int min_component_triangles = 500;   ///< connected components with fewer triangles are dropped
    double merge_distance_voxels = 0.0;  ///< vertices closer than this many voxels are merged; 0 =
                                         ///< off (marching cubes already shares edge vertices)
    int taubin_iterations = 0;           ///< light non-shrinking smoothing; 0 = off

    /// Throws ConfigError naming the field and bound.
    void Validate() const;
    /// The fields for run records.
    [[nodiscard]] nlohmann::json ToJson() const;
};

/// What ExtractMesh produced and removed.
struct MeshSummary {
    int64_t vertices = 0, triangles = 0;
    int64_t components_dropped = 0, triangles_dropped = 0;
    /// The counts for run records.
    [[nodiscard]] nlohmann::json ToJson() const;
};

/// Extracts the zero level set of `volume` as a triangle mesh (positions, normals, faces; no
/// colour), then cleans it up.
core::Scene ExtractMesh(const TsdfVolume& volume, const MeshCleanupConfig& cleanup,
                        MeshSummary& summary);

}  // namespace utto::recon

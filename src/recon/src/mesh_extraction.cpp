#include "utto/recon/mesh_extraction.hpp"

#include <nlohmann/json.hpp>

#include "open3d_bridge.hpp"
#include "utto/core/error.hpp"
#include "utto/recon/mesh_cleanup.hpp"

namespace utto::recon {

void MeshCleanupConfig::Validate() const {
    if (min_component_triangles < 0)
        throw core::ConfigError("mesh.min_component_triangles = " +
                                std::to_string(min_component_triangles) + ": must be >= 0");
    if (merge_distance_voxels < 0)
        throw core::ConfigError("mesh.merge_distance_voxels = " +
                                std::to_string(merge_distance_voxels) + ": must be >= 0");
    if (taubin_iterations < 0)
        throw core::ConfigError("mesh.taubin_iterations = " + std::to_string(taubin_iterations) +
                                ": must be >= 0");
}

nlohmann::json MeshCleanupConfig::ToJson() const {
    return {{"min_component_triangles", min_component_triangles},
            {"merge_distance_voxels", merge_distance_voxels},
            {"taubin_iterations", taubin_iterations}};
}

nlohmann::json MeshSummary::ToJson() const {
    return {{"vertices", vertices},
            {"triangles", triangles},
            {"components_dropped", components_dropped},
            {"triangles_dropped", triangles_dropped}};
}

core::Scene ExtractMesh(const TsdfVolume& volume, const MeshCleanupConfig& cleanup,
                        MeshSummary& summary) {
    cleanup.Validate();
    summary = MeshSummary{};
    static_assert(sizeof(TsdfVoxel) == 2 * sizeof(float), "voxels cross as (tsdf, weight) pairs");
    open3d_bridge::TsdfBlocks blocks;
    blocks.block_size = TsdfVolume::kBlock;
    blocks.voxel_size = volume.config().voxel_size;
    blocks.truncation = volume.config().Truncation();
    blocks.keys.reserve(3 * volume.NumBlocks());
    blocks.voxels.reserve(volume.NumBlocks());
    for (size_t b = 0; b < volume.NumBlocks(); ++b) {
        const Eigen::Vector3i key = volume.BlockKey(b);
        blocks.keys.insert(blocks.keys.end(), {key.x(), key.y(), key.z()});
        blocks.voxels.push_back(reinterpret_cast<const float*>(volume.BlockVoxels(b)));
    }
    const open3d_bridge::Mesh mesh = open3d_bridge::Load().extract_mesh(
        blocks, cleanup.merge_distance_voxels * blocks.voxel_size, cleanup.taubin_iterations);

    core::Scene scene;
    const auto nv = static_cast<Eigen::Index>(mesh.positions.size() / 3);
    const auto nf = static_cast<Eigen::Index>(mesh.triangles.size() / 3);
    scene.positions = Eigen::Map<const core::Points3f>(mesh.positions.data(), nv, 3);
    scene.normals = Eigen::Map<const core::Points3f>(mesh.normals.data(), nv, 3);
    scene.faces = Eigen::Map<const core::Faces3i>(mesh.triangles.data(), nf, 3);
    if (cleanup.min_component_triangles > 0) {
        const ComponentSummary cs = RemoveSmallComponents(scene, cleanup.min_component_triangles);
        summary.components_dropped = cs.components_dropped;
        summary.triangles_dropped = cs.triangles_dropped;
    }
    summary.vertices = scene.positions.rows();
    summary.triangles = scene.faces.rows();
    return scene;
}

}  // namespace utto::recon

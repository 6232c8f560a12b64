#include "utto/recon/mesh_extraction.hpp"

#include <open3d/geometry/TriangleMesh.h>
#include <open3d/pipelines/integration/ScalableTSDFVolume.h>
#include <open3d/pipelines/integration/UniformTSDFVolume.h>

#include <memory>
#include <nlohmann/json.hpp>

#include "utto/core/error.hpp"
#include "utto/recon/mesh_cleanup.hpp"

namespace utto::recon {

namespace o3i = open3d::pipelines::integration;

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
    constexpr int kB = TsdfVolume::kBlock;
    const double vs = volume.config().voxel_size;
    const double trunc = volume.config().Truncation();
    // Same voxel convention as Open3D's legacy volumes: unit (x, y, z) spans
    // [x, x + 1) * unit_length, voxel centres at (i + 0.5) * voxel_length.
    o3i::ScalableTSDFVolume o3d(vs, trunc, o3i::TSDFVolumeColorType::NoColor, kB, 4);
    for (size_t b = 0; b < volume.NumBlocks(); ++b) {
        const Eigen::Vector3i key = volume.BlockKey(b);
        auto unit = std::make_shared<o3i::UniformTSDFVolume>(
            vs * kB, kB, trunc, o3i::TSDFVolumeColorType::NoColor, key.cast<double>() * vs * kB);
        const TsdfVoxel* src = volume.BlockVoxels(b);
        for (int z = 0; z < kB; ++z)
            for (int y = 0; y < kB; ++y)
                for (int x = 0; x < kB; ++x) {
                    const TsdfVoxel& v = src[(z * kB + y) * kB + x];
                    auto& dst = unit->voxels_[static_cast<size_t>(unit->IndexOf(x, y, z))];
                    dst.tsdf_ = v.tsdf;
                    dst.weight_ = v.weight;
                }
        auto& slot = o3d.volume_units_[key];
        slot.volume_ = unit;
        slot.index_ = key;
    }
    std::shared_ptr<open3d::geometry::TriangleMesh> mesh = o3d.ExtractTriangleMesh();
    if (cleanup.merge_distance_voxels > 0)
        mesh->MergeCloseVertices(cleanup.merge_distance_voxels * vs);
    mesh->RemoveDegenerateTriangles();
    mesh->RemoveUnreferencedVertices();
    if (cleanup.taubin_iterations > 0) mesh = mesh->FilterSmoothTaubin(cleanup.taubin_iterations);
    mesh->vertex_colors_.clear();
    mesh->ComputeVertexNormals();

    core::Scene scene;
    const auto nv = static_cast<Eigen::Index>(mesh->vertices_.size());
    const auto nf = static_cast<Eigen::Index>(mesh->triangles_.size());
    scene.positions.resize(nv, 3);
    scene.normals.resize(nv, 3);
    scene.faces.resize(nf, 3);
    for (Eigen::Index i = 0; i < nv; ++i) {
        scene.positions.row(i) = mesh->vertices_[static_cast<size_t>(i)].cast<float>().transpose();
        scene.normals.row(i) =
            mesh->vertex_normals_[static_cast<size_t>(i)].cast<float>().transpose();
    }
    for (Eigen::Index f = 0; f < nf; ++f)
        scene.faces.row(f) = mesh->triangles_[static_cast<size_t>(f)].transpose();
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

// Marching cubes and mesh clean-up with Open3D, inside the Open3D plugin module
// (open3d_bridge.hpp).
#include <open3d/geometry/TriangleMesh.h>
#include <open3d/pipelines/integration/ScalableTSDFVolume.h>
#include <open3d/pipelines/integration/UniformTSDFVolume.h>

#include <memory>

#include "open3d_bridge.hpp"

namespace utto::recon::open3d_bridge {

namespace o3i = open3d::pipelines::integration;

Mesh ExtractMesh(const TsdfBlocks& volume, double merge_distance, int taubin_iterations) {
    const int kB = volume.block_size;
    const double vs = volume.voxel_size;
    // Same voxel convention as Open3D's legacy volumes: unit (x, y, z) spans
    // [x, x + 1) * unit_length, voxel centres at (i + 0.5) * voxel_length.
    o3i::ScalableTSDFVolume o3d(vs, volume.truncation, o3i::TSDFVolumeColorType::NoColor, kB, 4);
    for (size_t b = 0; b < volume.voxels.size(); ++b) {
        const Eigen::Vector3i key(volume.keys[3 * b], volume.keys[3 * b + 1],
                                  volume.keys[3 * b + 2]);
        auto unit = std::make_shared<o3i::UniformTSDFVolume>(vs * kB, kB, volume.truncation,
                                                             o3i::TSDFVolumeColorType::NoColor,
                                                             key.cast<double>() * vs * kB);
        const float* src = volume.voxels[b];
        for (int z = 0; z < kB; ++z)
            for (int y = 0; y < kB; ++y)
                for (int x = 0; x < kB; ++x) {
                    const float* v = src + 2 * ((z * kB + y) * kB + x);
                    auto& dst = unit->voxels_[static_cast<size_t>(unit->IndexOf(x, y, z))];
                    dst.tsdf_ = v[0];
                    dst.weight_ = v[1];
                }
        auto& slot = o3d.volume_units_[key];
        slot.volume_ = unit;
        slot.index_ = key;
    }
    std::shared_ptr<open3d::geometry::TriangleMesh> mesh = o3d.ExtractTriangleMesh();
    if (merge_distance > 0) mesh->MergeCloseVertices(merge_distance);
    mesh->RemoveDegenerateTriangles();
    mesh->RemoveUnreferencedVertices();
    if (taubin_iterations > 0) mesh = mesh->FilterSmoothTaubin(taubin_iterations);
    mesh->vertex_colors_.clear();
    mesh->ComputeVertexNormals();

    Mesh out;
    const size_t nv = mesh->vertices_.size(), nf = mesh->triangles_.size();
    out.positions.resize(3 * nv);
    out.normals.resize(3 * nv);
    out.triangles.resize(3 * nf);
    for (size_t i = 0; i < nv; ++i)
        for (int c = 0; c < 3; ++c) {
            out.positions[3 * i + c] = static_cast<float>(mesh->vertices_[i][c]);
            out.normals[3 * i + c] = static_cast<float>(mesh->vertex_normals_[i][c]);
        }
    for (size_t f = 0; f < nf; ++f)
        for (int c = 0; c < 3; ++c) out.triangles[3 * f + c] = mesh->triangles_[f][c];
    return out;
}

}  // namespace utto::recon::open3d_bridge

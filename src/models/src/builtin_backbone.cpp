#include "utto/models/builtin_backbone.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cstdlib>
#include <filesystem>
#include <utility>

#include "utto/core/error.hpp"
#include "utto/models/text_encoder.hpp"

namespace utto::models {

std::string DefaultBuiltinBackboneWeights() {
    if (const char* env = std::getenv("UTTO_BUILTIN_BACKBONE"); env != nullptr && *env != '\0')
        return env;
    return std::string(UTTO_DATA_DIR_BUILTIN) + "/builtin_backbone.bin";
}

BuiltinBackbone::BuiltinBackbone(BackboneWeights weights, std::string source)
    : weights_(std::move(weights)), source_(std::move(source)) {
    weights_.mlp.Validate();
    descriptor_options().Validate();
    if (weights_.mlp.InputDim() != DescriptorDim(descriptor_options()))
        throw core::Error("builtin backbone: network input " +
                          std::to_string(weights_.mlp.InputDim()) + " != descriptor dimension " +
                          std::to_string(DescriptorDim(descriptor_options())));
}

BuiltinBackbone BuiltinBackbone::Load(const std::string& path) {
    if (!std::filesystem::exists(path))
        throw core::FileError(path, "file",
                              "the built-in backbone weights are missing (set "
                              "UTTO_BUILTIN_BACKBONE or run utto train-backbone)");
    BackboneWeights w = ReadBackboneWeights(path);
    try {
        return BuiltinBackbone(std::move(w), path);
    } catch (const core::ConfigError& e) {
        throw core::FileError(path, "radii", e.what());
    } catch (const core::Error& e) {
        throw core::FileError(path, "layers", e.what());
    }
}

DescriptorOptions BuiltinBackbone::descriptor_options() const {
    DescriptorOptions o;
    o.radii = weights_.radii;
    o.normals = weights_.normals;
    o.context = weights_.context;
    return o;
}

core::MatrixXfR BuiltinBackbone::EmbedVoxels(const VoxelGrid& grid) const {
    core::MatrixXfR e = weights_.mlp.Forward(ComputeDescriptors(grid, descriptor_options()));
    NormalizeRows(&e);
    return e;
}

IndexedEmbeddings BuiltinBackbone::EmbedIndexed(const core::Points3f& positions,
                                                const core::Points3f& normals) const {
    ValidateGeometry(positions, normals, "builtin backbone");
    VoxelGrid grid = Voxelize(positions, normals, weights_.voxel_size);
    core::MatrixXfR ev = EmbedVoxels(grid);
    return {std::move(ev), std::move(grid.point_voxel)};
}

core::MatrixXfR BuiltinBackbone::Embed(const core::Points3f& positions,
                                       const core::Points3f& normals) const {
    const IndexedEmbeddings e = EmbedIndexed(positions, normals);
    core::MatrixXfR out(positions.rows(), e.table.cols());
    tbb::parallel_for(tbb::blocked_range<Eigen::Index>(0, positions.rows(), 4096),
                      [&](const tbb::blocked_range<Eigen::Index>& r) {
                          for (Eigen::Index i = r.begin(); i != r.end(); ++i)
                              out.row(i) = e.table.row(e.index[static_cast<size_t>(i)]);
                      });
    return out;
}

std::string BuiltinBackbone::Describe() const {
    return "builtin geometric backbone (" + std::to_string(weights_.mlp.InputDim()) + " -> " +
           std::to_string(weights_.mlp.OutputDim()) + ", " + source_ + ")";
}

}  // namespace utto::models

#pragma once
// The built-in geometric backbone: voxelise at 2 cm (mean positions and normals), multi-scale
// geometric descriptors per voxel (geometric_descriptors.hpp; with the object context of
// context_features.hpp when the weights say so), a small MLP into the built-in
// WordNet text space (d = 256), each vertex takes its voxel's unit embedding. Geometry only,
// deterministic. Weights: src/models/data/builtin_backbone.bin (trained by
// `utto train-backbone` on SynthRooms train seeds), overridable by $UTTO_BUILTIN_BACKBONE.

#include <string>

#include "utto/models/backbone.hpp"
#include "utto/models/geometric_descriptors.hpp"
#include "utto/models/mlp.hpp"

namespace utto::models {

/// The weights path: $UTTO_BUILTIN_BACKBONE if set, else the committed file in the source tree.
std::string DefaultBuiltinBackboneWeights();

class BuiltinBackbone final : public Backbone {
  public:
    explicit BuiltinBackbone(BackboneWeights weights, std::string source = "");
    /// Loads a weights file; throws FileError when it is missing or corrupt.
    static BuiltinBackbone Load(const std::string& path);
    [[nodiscard]] core::MatrixXfR Embed(const core::Points3f& positions,
                                        const core::Points3f& normals) const override;
    /// The voxels' embeddings and every vertex's voxel (no V x d copy).
    [[nodiscard]] IndexedEmbeddings EmbedIndexed(const core::Points3f& positions,
                                                 const core::Points3f& normals) const override;
    /// Unit embeddings of every voxel of a grid (the training code's view).
    [[nodiscard]] core::MatrixXfR EmbedVoxels(const VoxelGrid& grid) const;
    [[nodiscard]] std::string Describe() const override;
    [[nodiscard]] const BackboneWeights& weights() const { return weights_; }
    [[nodiscard]] DescriptorOptions descriptor_options() const;

  private:
    BackboneWeights weights_;
    std::string source_;
};

}  // namespace utto::models

#pragma once
// Frozen 3D backbones: geometry in (positions and normals, V x 3 float32 each; never colour),
// V x d float32 embeddings in a text encoder's space out (docs/method.md §2.4). Specs for
// MakeBackbone:
//   torchscript:MODEL.pt        a TorchScript module, contract in torch_models.hpp
//   cmd:PROGRAM {in} {out}      an external program, contract in command_backbone.hpp
//   builtin[:WEIGHTS.bin]       the built-in geometric backbone (builtin_backbone.hpp)

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "utto/core/types.hpp"

namespace utto::models {

/// Embeddings as a table of rows and, per vertex, the row it takes: a backbone that embeds voxels
/// shares one row among a voxel's vertices, and the V x d matrix need never be written out.
/// `index` empty: row v of the table is vertex v's.
struct IndexedEmbeddings {
    core::MatrixXfR table;
    std::vector<int32_t> index;
    /// The V x d matrix (row v = table row index[v]).
    [[nodiscard]] core::MatrixXfR Expand() const;
};

class Backbone {
  public:
    virtual ~Backbone() = default;
    /// V x d embeddings of the vertices; throws Error naming the model on bad output.
    [[nodiscard]] virtual core::MatrixXfR Embed(const core::Points3f& positions,
                                                const core::Points3f& normals) const = 0;
    /// The same embeddings, as a table and an index where the model has one (the default wraps
    /// Embed: no index).
    [[nodiscard]] virtual IndexedEmbeddings EmbedIndexed(const core::Points3f& positions,
                                                         const core::Points3f& normals) const {
        return {Embed(positions, normals), {}};
    }
    /// A short description for run records.
    [[nodiscard]] virtual std::string Describe() const = 0;
};

struct BackboneOptions {
    double timeout_s = 600.0;  ///< cmd: wall-clock limit of one run, > 0
    int threads = 0;           ///< torchscript: intra-op threads; 0 = all cores
    void Validate() const;     ///< throws ConfigError naming the field and the bound
};

/// Builds a backbone from a spec (see the header comment); throws ConfigError on a bad spec.
std::unique_ptr<Backbone> MakeBackbone(const std::string& spec,
                                       const BackboneOptions& options = {});

/// Checks a backbone's output: `rows` rows, at least one column, finite values. Throws Error
/// starting with `who`.
void ValidateEmbeddings(const core::MatrixXfR& embeddings, int64_t rows, const std::string& who);
/// The same for a table and index: `rows` vertices, every index a row of the table.
void ValidateEmbeddings(const IndexedEmbeddings& embeddings, int64_t rows, const std::string& who);

/// Checks the input geometry: V x 3 positions and normals with the same V > 0, finite values.
void ValidateGeometry(const core::Points3f& positions, const core::Points3f& normals,
                      const std::string& who);

}  // namespace utto::models

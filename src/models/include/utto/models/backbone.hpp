#pragma once
// Frozen 3D backbones: geometry in (positions and normals, V x 3 float32 each; never colour),
// V x d float32 embeddings in a text encoder's space out (docs/method.md §2.4). Specs for
// MakeBackbone:
//   torchscript:MODEL.pt        a TorchScript module, contract in torch_models.hpp
//   cmd:PROGRAM {in} {out}      an external program, contract in command_backbone.hpp
//   builtin[:WEIGHTS.bin]       the built-in geometric backbone (builtin_backbone.hpp)

#include <memory>
#include <string>

#include "utto/core/types.hpp"

namespace utto::models {

class Backbone {
  public:
    virtual ~Backbone() = default;
    /// V x d embeddings of the vertices; throws Error naming the model on bad output.
    [[nodiscard]] virtual core::MatrixXfR Embed(const core::Points3f& positions,
                                                const core::Points3f& normals) const = 0;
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

/// Checks the input geometry: V x 3 positions and normals with the same V > 0, finite values.
void ValidateGeometry(const core::Points3f& positions, const core::Points3f& normals,
                      const std::string& who);

}  // namespace utto::models

#pragma once
// A small multilayer perceptron (standardised input, ReLU hidden layers, linear output) and its
// weights file: "UTTOBBW1" magic, version, descriptor radii, dims, a free-text provenance note
// (training command and seeds), then float32 arrays, then a CRC-32 of everything before it.

#include <cstdint>
#include <string>
#include <vector>

#include "utto/core/types.hpp"
#include "utto/models/geometric_descriptors.hpp"

namespace utto::models {

struct MlpLayer {
    core::MatrixXfR weight;  ///< out x in
    Eigen::VectorXf bias;    ///< out
};

struct Mlp {
    Eigen::VectorXf input_mean;   ///< in
    Eigen::VectorXf input_scale;  ///< in: x -> (x - mean) * scale
    std::vector<MlpLayer> layers;
    [[nodiscard]] int InputDim() const { return static_cast<int>(input_mean.size()); }
    [[nodiscard]] int OutputDim() const;
    /// N x out outputs of N x in inputs (ReLU after every layer but the last), in parallel.
    [[nodiscard]] core::MatrixXfR Forward(const core::MatrixXfR& x) const;
    /// Throws Error when dimensions do not chain or values are not finite.
    void Validate() const;
};

/// Version 2 adds the descriptors' normal source after the radii (version 1 files read as
/// DescriptorNormals::kInput); version 3 adds the object-context flag after it (earlier versions
/// read as no context).
inline constexpr uint32_t kBackboneWeightsVersion = 3;

/// Everything in a built-in backbone weights file.
struct BackboneWeights {
    float voxel_size = 0.02f;
    std::vector<float> radii;
    DescriptorNormals normals = DescriptorNormals::kInput;  ///< what the |n_z| features read
    bool context = false;  ///< descriptors end with the object context (default ContextOptions)
    std::string note;      ///< training command, seeds, figures
    Mlp mlp;
};

/// Writes the weights file atomically.
void WriteBackboneWeights(const std::string& path, const BackboneWeights& weights);
/// Reads a weights file; throws FileError naming the path and the field on any defect.
BackboneWeights ReadBackboneWeights(const std::string& path);

}  // namespace utto::models

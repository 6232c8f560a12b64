#pragma once
// `utto phi`: per-vertex image features of a scene (phi.hpp) written as a V x e float32 .npy,
// with a run record beside it (OUT.json), for `utto refine --phi`.

#include <string>

#include "utto/pipelines/phi.hpp"

namespace utto::pipelines {

struct PhiConfig {
    std::string scene;                      ///< PLY mesh or point cloud
    std::string out;                        ///< the .npy to write
    std::string image_encoder = "builtin";  ///< builtin | torchscript:MODEL.pt
    PhiOptions phi;                         ///< views, rendering size, ...
    int threads = 0;                        ///< 0 = all cores
    std::string command_line;               ///< recorded in the run record
    void Validate() const;                  ///< throws ConfigError naming the field
};

struct PhiRunSummary {
    int64_t vertices = 0;
    int64_t dim = 0;
    int64_t seen_vertices = 0;
    int views = 0;
    double seconds = 0.0;
    std::string record_path;
    /// One line: "phi 150000 x 26, seen 97.1% of vertices in 12 views, 1.2 s -> OUT".
    [[nodiscard]] std::string BriefReport(const std::string& out) const;
};

/// Computes phi of `config.scene`, writes `config.out` and `config.out + ".json"`.
PhiRunSummary RunPhi(const PhiConfig& config);

}  // namespace utto::pipelines

#pragma once
// The hook through which `utto segment` obtains image-encoder features phi (docs/method.md §2.3): R
// colourised depth renderings from inside the scene, encoded and back-projected per vertex.

#include <string>

#include "utto/core/types.hpp"

namespace utto::pipelines {

struct ScenePhi {
    core::MatrixXfR phi;  ///< V x e; 0 rows when phi is not available
    std::string note;     ///< why phi is missing, or how it was made (recorded in run.json)
};

/// phi of `scene` from the image encoder `image_encoder_spec` (ComputeVertexFeatures with its
/// default views), with a note for run.json saying how it was made.
ScenePhi ComputeScenePhi(const core::Scene& scene, const std::string& image_encoder_spec,
                         int threads);

}  // namespace utto::pipelines

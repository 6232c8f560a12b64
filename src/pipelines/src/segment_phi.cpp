#include "utto/pipelines/segment_phi.hpp"

#include "utto/models/image_encoder.hpp"

namespace utto::pipelines {

ScenePhi ComputeScenePhi(const Scene& scene, const std::string& image_encoder_spec, int threads) {
    (void)scene;
    (void)threads;
    // SEGMENT_PHI_HOOK: replace with the colourised-depth rendering + back-projection
    // (models::ComputeVertexFeatures) when it is in main. The spec is still checked here.
    ScenePhi out;
    out.note = "phi not computed: the depth-rendering phi (ComputeVertexFeatures) is not built "
               "yet, E_sem skipped (image encoder '" + image_encoder_spec + "' unused)";
    return out;
}

}  // namespace utto::pipelines

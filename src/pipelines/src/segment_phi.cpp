#include "utto/pipelines/segment_phi.hpp"

#include "utto/models/image_encoder.hpp"
#include "utto/pipelines/phi.hpp"

namespace utto::pipelines {

ScenePhi ComputeScenePhi(const core::Scene& scene, const std::string& image_encoder_spec,
                         int threads) {
    models::ImageEncoderOptions eo;
    eo.threads = threads;
    const auto encoder = models::MakeImageEncoder(image_encoder_spec, eo);
    PhiResult r = ComputeVertexFeatures(scene, *encoder);
    ScenePhi out;
    out.note = "phi from " + encoder->Describe() + " on " + std::to_string(r.poses.size()) +
               " colourised depth renderings; " + std::to_string(r.seen_vertices) + " of " +
               std::to_string(scene.NumVertices()) + " vertices seen";
    out.phi = std::move(r.phi);
    return out;
}

}  // namespace utto::pipelines

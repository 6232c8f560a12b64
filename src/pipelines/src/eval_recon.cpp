#include "utto/pipelines/eval_recon.hpp"

#include "utto/core/error.hpp"
#include "utto/io/ply.hpp"
#include "utto/io/provenance.hpp"

namespace utto::pipelines {

void EvalReconConfig::Validate() const {
    if (mesh.empty()) throw ConfigError("eval_recon.mesh: must be given");
    if (reference.empty()) throw ConfigError("eval_recon.reference: must be given");
    metrics.Validate();
}

recon::SurfaceMetrics RunEvalRecon(const EvalReconConfig& config) {
    config.Validate();
    const Scene est = io::ReadPly(config.mesh);
    const Scene ref = io::ReadPly(config.reference);
    if (est.NumVertices() == 0) throw FileError(config.mesh, "vertex", "mesh has no vertices");
    if (ref.NumVertices() == 0) throw FileError(config.reference, "vertex", "mesh has no vertices");
    const recon::SurfaceMetrics m = recon::CompareSurfaces(est, ref, config.metrics);
    if (!config.out_json.empty()) {
        nlohmann::json doc = io::RunRecordHeader(config.command_line, false);
        doc["inputs"] = {io::DescribeInput(config.mesh), io::DescribeInput(config.reference)};
        doc["sample_spacing"] = config.metrics.sample_spacing;
        doc["samples"] = {{"mesh", m.samples_estimate}, {"reference", m.samples_reference}};
        doc["accuracy_m"] = {{"mean", m.accuracy_mean}, {"median", m.accuracy_median}};
        doc["completeness_m"] = {{"mean", m.completeness_mean}, {"median", m.completeness_median}};
        nlohmann::json scores = nlohmann::json::array();
        for (const auto& s : m.scores)
            scores.push_back({{"threshold_m", s.threshold}, {"precision", s.precision}, {"recall", s.recall}, {"fscore", s.fscore}});
        doc["scores"] = scores;
        io::WriteJson(config.out_json, doc);
    }
    return m;
}

}  // namespace utto::pipelines

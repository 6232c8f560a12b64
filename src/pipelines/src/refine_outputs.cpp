#include "utto/pipelines/refine_outputs.hpp"

#include "utto/io/npy.hpp"
#include "utto/io/ply.hpp"

namespace utto::pipelines {

RefineOutputs WriteRefineOutputs(io::StagedOutputDir& out, const core::Scene& geometry,
                                 const core::RefineResult& r, const std::vector<int>& ids) {
    const int64_t n = geometry.NumVertices();
    RefineOutputs o;
    o.labelled.positions = geometry.positions;
    o.labelled.normals = geometry.normals;
    o.labelled.faces = geometry.faces;
    auto& label = o.labelled.scalars["label"];
    auto& confidence = o.labelled.scalars["confidence"];
    auto& uncertainty = o.labelled.scalars["uncertainty"];
    label.resize(static_cast<size_t>(n));
    confidence.resize(static_cast<size_t>(n));
    uncertainty.resize(static_cast<size_t>(n));
    int64_t changed = 0;
    double u_sum = 0.0;
    for (int64_t v = 0; v < n; ++v) {
        const auto i = static_cast<size_t>(v);
        label[i] = ids[static_cast<size_t>(r.labels[i])];
        confidence[i] = r.confidence[i];
        uncertainty[i] = 1.0 - r.reliability[i];
        u_sum += uncertainty[i];
        Eigen::Index best = 0;
        r.unary.row(v).maxCoeff(&best);
        changed += best != r.labels[i] ? 1 : 0;
    }
    o.mean_uncertainty = u_sum / static_cast<double>(n);
    o.changed_fraction = static_cast<double>(changed) / static_cast<double>(n);
    io::WritePly(out.Path("labels.ply"), o.labelled);
    io::WriteNpy(out.Path("probs.npy"), r.probs);
    io::WriteNpy(out.Path("unary.npy"), r.unary);
    return o;
}

nlohmann::json RefineResultJson(const core::RefineResult& r) {
    nlohmann::json solver = r.solve.ToJson();
    solver["simplex_deviation"] = r.simplex_deviation;
    return {{"graphs",
             {{"geo_edges", r.geo_edges},
              {"sem_edges", r.sem_edges},
              {"geo_sigma", r.geo_sigma},
              {"sem_sigma", r.sem_sigma}}},
            {"solver", solver}};
}

}  // namespace utto::pipelines

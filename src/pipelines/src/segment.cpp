#include "utto/pipelines/segment.hpp"

#include <cmath>
#include <cstdio>
#include <memory>

#include "utto/core/error.hpp"
#include "utto/core/graph.hpp"
#include "utto/core/normals.hpp"
#include "utto/core/stopwatch.hpp"
#include "utto/core/tta.hpp"
#include "utto/io/atomic_file.hpp"
#include "utto/io/npy.hpp"
#include "utto/io/ply.hpp"
#include "utto/io/provenance.hpp"
#include "utto/models/backbone.hpp"
#include "utto/models/colormap.hpp"
#include "utto/models/prompt_templates.hpp"
#include "utto/models/text_encoder.hpp"
#include "utto/pipelines/refine_outputs.hpp"
#include "utto/pipelines/segment_phi.hpp"
#include "utto/pipelines/threading.hpp"
#include "utto/render/top_view.hpp"

namespace utto::pipelines {
namespace {

/// The scene as the pipeline uses it: geometry only, normals present (estimated and oriented when
/// the file has none, or when `as_cloud` keeps only its positions).
core::Scene ReadGeometry(const std::string& path, bool as_cloud, std::vector<std::string>* notes) {
    const core::Scene in = ReadScenePly(path);
    core::Scene g;
    g.positions = in.positions;
    if (!as_cloud) g.faces = in.faces;
    if (!as_cloud && in.HasNormals() && in.normals.allFinite()) {
        g.normals = in.normals;
    } else {
        bool oriented = false;
        const core::NormalOrientationOptions orientation;
        core::NormalOrientationReport report;
        g.normals =
            core::EstimateNormals(g.positions, g.faces, 16, &oriented, &orientation, &report);
        if (as_cloud) notes->push_back("read as a point cloud: faces and normals ignored");
        if (g.HasFaces()) {
            notes->push_back("normals estimated from faces");
        } else {
            char cell[32];
            std::snprintf(cell, sizeof cell, "%.3f", report.voxel);
            notes->push_back(
                "normals estimated from 16 nearest neighbours, oriented towards "
                "free space (" +
                std::string(cell) + " m cells)");
        }
    }
    return g;
}

/// Backbone-only prediction of the baseline: Y = softmax(tau cos(H, T)) of the identity view.
void Baseline(const core::MatrixXfR& h, const core::MatrixXfR& prototypes, double tau,
              core::RefineResult* r) {
    r->unary = core::CosineSoftmax(h, prototypes, tau);
    r->probs = r->unary;
    const auto n = r->probs.rows();
    const double log_c = std::log(static_cast<double>(std::max<Eigen::Index>(2, r->probs.cols())));
    r->labels.resize(static_cast<size_t>(n));
    r->confidence.resize(static_cast<size_t>(n));
    r->reliability.resize(static_cast<size_t>(n));
    for (Eigen::Index v = 0; v < n; ++v) {
        Eigen::Index best = 0;
        r->confidence[static_cast<size_t>(v)] = r->probs.row(v).maxCoeff(&best);
        r->labels[static_cast<size_t>(v)] = static_cast<int32_t>(best);
        double ent = 0.0;
        for (Eigen::Index c = 0; c < r->probs.cols(); ++c) {
            const double p = r->probs(v, c);
            if (p > 0) ent -= p * std::log(p);
        }
        r->reliability[static_cast<size_t>(v)] =
            static_cast<float>(1.0 - ent / log_c);  // u = normalised entropy
    }
}

core::Scene Coloured(const core::Scene& g, core::Colors3u colors) {
    core::Scene s;
    s.positions = g.positions;
    s.faces = g.faces;
    s.colors = std::move(colors);
    return s;
}

}  // namespace

core::Scene ReadScenePly(const std::string& path) {
    core::Scene in = io::ReadPly(path);
    if (in.NumVertices() == 0)
        throw core::FileError(path, "element vertex", "the scene has no vertices");
    if (!in.positions.allFinite())
        throw core::FileError(path, "vertex x/y/z", "contains NaN or Inf");
    return in;
}

void SegmentConfig::Validate() const {
    if (scene.empty()) throw core::ConfigError("--scene: required");
    if (out_dir.empty()) throw core::ConfigError("--out: required");
    if (backbone_timeout_s <= 0) throw core::ConfigError("backbone_timeout_s must be > 0");
    tta.Validate();
    refine.Validate();
}

nlohmann::json SegmentConfig::ToJson() const {
    return {{"mode", no_utto ? "backbone" : "utto"},
            {"backbone", backbone},
            {"text_encoder", text_encoder},
            {"image_encoder", image_encoder},
            {"templates", templates},
            {"as_cloud", as_cloud},
            {"tta", tta.ToJson()},
            {"refine", refine.ToJson()},
            {"backbone_timeout_s", backbone_timeout_s},
            {"threads", threads}};
}

SegmentReport RunSegment(const SegmentConfig& cfg) {
    cfg.Validate();
    SegmentReport rep;
    auto say = [&](const std::string& s) {
        if (cfg.progress) cfg.progress(s);
    };

    // 1. Inputs, all checked before anything is written.
    core::Stopwatch stage;
    const eval::LabelSet set =
        cfg.label_set.NumClasses() > 0 ? cfg.label_set : ResolveSegmentClasses(cfg.classes);
    const std::string templ_spec =
        !cfg.templates.empty() ? cfg.templates : (cfg.no_utto ? "single" : "clip80");
    const std::vector<std::string> templates = models::ResolveTemplates(templ_spec);
    core::Scene g;
    RunInArena(cfg.threads, [&] { g = ReadGeometry(cfg.scene, cfg.as_cloud, &rep.notes); });
    const int64_t n = g.NumVertices();
    core::MatrixXfR phi;
    if (!cfg.phi.empty()) {
        phi = io::ReadNpyMatrix(cfg.phi, "phi");
        if (phi.rows() != n)
            throw core::FileError(cfg.phi, "shape[0]",
                                  "has " + std::to_string(phi.rows()) + " rows for " +
                                      std::to_string(n) + " vertices");
        if (!phi.allFinite()) throw core::FileError(cfg.phi, "values", "contains NaN or Inf");
    }
    rep.read_s = stage.Seconds();

    // 2. Text prototypes.
    stage.Restart();
    const auto text = models::MakeTextEncoder(cfg.text_encoder)->Encode(set.names, templates);
    for (const auto& note : text.notes) rep.notes.push_back("text: " + note);
    const core::MatrixXfR prototypes = text.Prototypes();
    rep.text_s = stage.Seconds();

    // 3. Backbone on every TTA view (same vertex order in every view).
    stage.Restart();
    models::BackboneOptions bopt;
    bopt.timeout_s = cfg.backbone_timeout_s;
    bopt.threads = cfg.threads;
    const auto backbone = models::MakeBackbone(cfg.backbone, bopt);
    core::TtaPlanOptions plan_opt = cfg.tta;
    if (cfg.no_utto) plan_opt.views = 1;
    const std::vector<core::Augmentation> plan =
        core::MakeTtaPlan(plan_opt, core::PlanCenter(g.positions));
    // The views stream through the TTA aggregation (each freed once added: memory for one view
    // and the running sums, not for all M); the backbone-only baseline keeps its single view.
    std::vector<core::MatrixXfR> views;
    std::unique_ptr<core::TtaAccumulator> accumulated;
    RunInArena(cfg.threads, [&] {  // the backbone's work too is bound by --threads
        for (size_t m = 0; m < plan.size(); ++m) {
            say("backbone view " + std::to_string(m + 1) + "/" + std::to_string(plan.size()));
            const core::Scene a = core::ApplyAugmentation(g, plan[m]);
            models::IndexedEmbeddings h = backbone->EmbedIndexed(a.positions, a.normals);
            models::ValidateEmbeddings(h, n, backbone->Describe());
            if (h.table.cols() != prototypes.cols()) {
                throw core::ConfigError("backbone " + backbone->Describe() +
                                        ": embedding dimension " + std::to_string(h.table.cols()) +
                                        " differs from the text encoder's " +
                                        std::to_string(prototypes.cols()));
            }
            if (cfg.no_utto) {
                views.push_back(h.index.empty() ? std::move(h.table) : h.Expand());
                continue;
            }
            if (!accumulated) {
                accumulated = std::make_unique<core::TtaAccumulator>(
                    n, static_cast<int>(plan.size()), prototypes, cfg.refine.tta);
            }
            const core::FeatureView view{h.table.data(), n, h.table.cols(),
                                         h.index.empty() ? nullptr : h.index.data(),
                                         h.table.rows()};
            accumulated->Add(view);
        }
    });
    rep.backbone_s = stage.Seconds() - (accumulated ? accumulated->seconds() : 0.0);

    // 4. phi for E_sem.
    stage.Restart();
    std::string phi_source = cfg.phi.empty() ? "none" : "file";
    if (!cfg.no_utto && cfg.phi.empty() && cfg.image_encoder != "none" && cfg.refine.lambda_s > 0) {
        ScenePhi sp = ComputeScenePhi(g, cfg.image_encoder, cfg.threads);
        rep.notes.push_back(sp.note);
        phi = std::move(sp.phi);
        phi_source = phi.rows() > 0 ? "image encoder" : "none";
    }
    rep.phi_used = phi.rows() > 0 && !cfg.no_utto;
    rep.phi_s = stage.Seconds();

    // 5. Refinement (or the backbone-only baseline).
    stage.Restart();
    core::RefineResult r;
    RunInArena(cfg.threads, [&] {
        if (cfg.no_utto) {
            Baseline(views[0], prototypes, cfg.refine.tta.tau, &r);
            return;
        }
        core::RefineInputs in;
        in.positions = &g.positions;
        in.normals = &g.normals;
        in.faces = g.HasFaces() ? &g.faces : nullptr;
        in.accumulated = accumulated.get();
        in.prototypes = &prototypes;
        in.phi = rep.phi_used ? &phi : nullptr;
        say("refining " + std::to_string(n) + " vertices, " + std::to_string(set.NumClasses()) +
            " classes");
        r = core::Refine(in, cfg.refine);
    });
    views.clear();
    rep.refine_s = stage.Seconds();

    // 6. Outputs, staged.
    stage.Restart();
    io::StagedOutputDir out(cfg.out_dir);
    const RefineOutputs written = WriteRefineOutputs(out, g, r, set.ids);
    const std::vector<double>& uncertainty = written.labelled.scalars.at("uncertainty");
    core::Colors3u label_rgb(n, 3), u_rgb(n, 3);
    for (int64_t v = 0; v < n; ++v) {
        const auto c = static_cast<size_t>(r.labels[static_cast<size_t>(v)]);
        for (int k = 0; k < 3; ++k) label_rgb(v, k) = set.colors[c][static_cast<size_t>(k)];
        u_rgb.row(v) =
            models::TurboRgb8(static_cast<float>(uncertainty[static_cast<size_t>(v)])).transpose();
    }
    io::WritePly(out.Path("labels_palette.ply"), Coloured(g, label_rgb));
    io::WritePly(out.Path("uncertainty.ply"), Coloured(g, u_rgb));
    render::WriteRgbPng(out.Path("labels_top.png"),
                        render::RenderTopView(g.positions, g.faces, label_rgb));
    render::WriteRgbPng(out.Path("uncertainty_top.png"),
                        render::RenderTopView(g.positions, g.faces, u_rgb));
    rep.write_s = stage.Seconds();

    rep.vertices = n;
    rep.classes = set.NumClasses();
    rep.views = static_cast<int>(plan.size());
    rep.templates = static_cast<int>(templates.size());
    rep.timings = r.timings;
    rep.solve = r.solve;
    rep.mean_uncertainty = written.mean_uncertainty;
    rep.changed_fraction = written.changed_fraction;
    rep.out_dir = cfg.out_dir;
    if (!rep.phi_used && !cfg.no_utto) rep.notes.push_back("E_sem skipped: no phi");

    nlohmann::json doc = io::RunRecordHeader(cfg.command_line, false);
    doc["inputs"] = {{"scene", io::DescribeInput(cfg.scene)}};
    if (!cfg.phi.empty()) doc["inputs"]["phi"] = io::DescribeInput(cfg.phi);
    if (std::filesystem::is_regular_file(cfg.classes))
        doc["inputs"]["classes"] = io::DescribeInput(cfg.classes);
    doc["streams_read"] = {"geometry"};
    doc["models"] = {{"backbone", backbone->Describe()},
                     {"text_encoder", cfg.text_encoder},
                     {"image_encoder", cfg.image_encoder},
                     {"phi_source", phi_source}};
    doc["parameters"] = cfg.ToJson();
    doc["parameters"]["templates"] = templ_spec;  // resolved
    doc["parameters"]["num_templates"] = templates.size();
    doc["parameters"]["views"] = plan.size();
    doc["parameters"]["tta"] =
        plan_opt.ToJson();  // as run (the baseline uses the identity view only)
    doc["shapes"] = {{"vertices", n},
                     {"classes", set.NumClasses()},
                     {"views", plan.size()},
                     {"dim", prototypes.cols()},
                     {"phi_dim", phi.cols()}};
    doc["labelset"] = set.name;
    doc["classes"] = set.names;
    doc["class_ids"] = set.ids;
    doc.update(RefineResultJson(r));
    if (cfg.no_utto) doc["solver"]["termination"] = "none";
    doc["time_s"] = {{"read", rep.read_s},
                     {"text_prototypes", rep.text_s + r.timings.prototypes_s},
                     {"text_encoder", rep.text_s},
                     {"backbone", rep.backbone_s},
                     {"phi", rep.phi_s},
                     {"tta_aggregation", r.timings.tta_s},
                     {"scene_prototypes", r.timings.prototypes_s},
                     {"consistency", r.timings.graphs_s + r.timings.solve_s},
                     {"graphs", r.timings.graphs_s},
                     {"solve", r.timings.solve_s},
                     {"refinement_total", rep.refine_s},
                     {"write", rep.write_s}};
    doc["summary"] = {{"mean_uncertainty", rep.mean_uncertainty},
                      {"changed_fraction", rep.changed_fraction}};
    doc["notes"] = rep.notes;
    doc["outputs"] = {"labels.ply",          "probs.npy",       "unary.npy",
                      "labels_palette.ply",  "uncertainty.ply", "labels_top.png",
                      "uncertainty_top.png", "run.json"};
    io::WriteJson(out.Path("run.json"), doc);
    out.Commit();
    return rep;
}

}  // namespace utto::pipelines

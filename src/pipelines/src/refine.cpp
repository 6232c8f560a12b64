#include "utto/pipelines/refine.hpp"

#include <tbb/parallel_for.h>

#include <atomic>
#include <cmath>
#include <cstdint>

#include "utto/core/error.hpp"
#include "utto/core/finite.hpp"
#include "utto/core/prototypes.hpp"
#include "utto/core/stopwatch.hpp"
#include "utto/io/atomic_file.hpp"
#include "utto/io/class_list.hpp"
#include "utto/io/mapped_file.hpp"
#include "utto/io/npy.hpp"
#include "utto/io/ply.hpp"
#include "utto/io/provenance.hpp"
#include "utto/pipelines/plan_file.hpp"
#include "utto/pipelines/refine_outputs.hpp"
#include "utto/pipelines/threading.hpp"

namespace utto::pipelines {
namespace {

/// Throws FileError at the first non-finite value of a float array.
void CheckFinite(const std::string& path, const float* data, int64_t rows, int64_t cols) {
    // Blocks in parallel (core::FirstNonFiniteRow); the first bad row is reported whatever the
    // thread count.
    std::atomic<int64_t> bad_row{rows};
    tbb::parallel_for(
        tbb::blocked_range<int64_t>(0, rows, 4096), [&](const tbb::blocked_range<int64_t>& r) {
            if (r.begin() >= bad_row.load()) return;
            const int64_t bad = core::FirstNonFiniteRow(data, r.begin(), r.end(), cols);
            if (bad == r.end()) return;
            int64_t seen = bad_row.load();
            while (bad < seen && !bad_row.compare_exchange_weak(seen, bad)) {
            }
        });
    if (bad_row.load() < rows)
        throw core::FileError(path, "row " + std::to_string(bad_row.load()),
                              "contains NaN or Inf (expected finite values)");
}

}  // namespace

std::string ViewPath(const std::string& pattern, int m, int views) {
    const auto pos = pattern.find("{m}");
    if (pos == std::string::npos) {
        if (views > 1)
            throw core::Error("--features " + pattern + ": expected a pattern with {m} for " +
                              std::to_string(views) + " views");
        return pattern;
    }
    std::string out = pattern;
    out.replace(pos, 3, std::to_string(m));
    return out;
}

RefinePipelineReport RunRefine(const RefinePipelineConfig& cfg) {
    cfg.refine.Validate();
    RefinePipelineReport rep;
    auto say = [&](const std::string& s) {
        if (cfg.progress) cfg.progress(s);
    };
    const core::Stopwatch load_clock;

    // 1. Read and check every input before anything is written.
    const core::Scene scene = io::ReadPly(cfg.scene);
    const int64_t n = scene.NumVertices();
    if (n == 0) throw core::FileError(cfg.scene, "element vertex", "the scene has no vertices");
    const PlanInfo plan = ReadPlanInfo(cfg.plan);
    if (plan.vertices != 0 && plan.vertices != n) {
        throw core::FileError(cfg.plan, "vertices",
                              "the plan was made for " + std::to_string(plan.vertices) +
                                  " vertices but " + cfg.scene + " has " + std::to_string(n));
    }
    const io::ClassList classes = io::ReadClassList(cfg.classes);
    const auto c = static_cast<int64_t>(classes.names.size());
    std::vector<int64_t> tshape;
    const std::vector<float> text = io::ReadNpyAsFloat(cfg.text, &tshape);
    if (tshape.size() != 2 && tshape.size() != 3)
        throw core::FileError(cfg.text, "shape", "expected C x d or C x K x d text embeddings");
    if (tshape[0] != c) {
        throw core::FileError(cfg.text, "shape[0]",
                              "has " + std::to_string(tshape[0]) + " classes but " + cfg.classes +
                                  " lists " + std::to_string(c));
    }
    const int64_t k = tshape.size() == 3 ? tshape[1] : 1, d = tshape.back();
    if (k < 1 || d < 1)
        throw core::FileError(cfg.text, "shape", "empty template or embedding dimension");
    CheckFinite(cfg.text, text.data(), c * k, d);

    // The views are read in place from the mapped files (io::NpyMatrixView) where their layout
    // allows: at d = 768 they are most of the command's input, and a copy would double its cost.
    std::vector<io::NpyMatrixView> views;
    std::vector<std::string> view_paths;
    for (int m = 0; m < plan.views; ++m) {
        const std::string path = ViewPath(cfg.features_pattern, m, plan.views);
        view_paths.push_back(path);
        const io::NpyHeader h = io::ReadNpyHeader(path);
        if (h.shape.size() != 2) throw core::FileError(path, "shape", "expected a 2-D V x d array");
        if (h.shape[0] != n) {
            throw core::FileError(path, "shape[0]",
                                  "has " + std::to_string(h.shape[0]) + " rows but the scene " +
                                      cfg.scene + " has " + std::to_string(n) + " vertices");
        }
        if (h.shape[1] != d) {
            throw core::FileError(path, "shape[1]",
                                  "embedding dimension " + std::to_string(h.shape[1]) +
                                      " differs from the text embeddings' " + std::to_string(d));
        }
        say("reading " + path);
        views.push_back(io::NpyMatrixView::Open(path, "features"));
        CheckFinite(path, views.back().data(), n, d);
    }
    core::MatrixXfR phi;
    if (!cfg.phi.empty()) {
        phi = io::ReadNpyMatrix(cfg.phi, "phi");
        if (phi.rows() != n) {
            throw core::FileError(cfg.phi, "shape[0]",
                                  "has " + std::to_string(phi.rows()) + " rows for " +
                                      std::to_string(n) + " vertices");
        }
        CheckFinite(cfg.phi, phi.data(), phi.rows(), phi.cols());
    }
    rep.load_s = load_clock.Seconds();

    // 2. UTTO.
    core::RefineResult r;
    RunInArena(cfg.threads, [&] {
        const core::MatrixXfR prototypes = core::PromptEnsemble(text.data(), c, k, d);
        std::vector<core::FeatureView> fv;
        for (const io::NpyMatrixView& v : views) fv.push_back({v.data(), v.rows(), v.cols()});
        core::RefineInputs in;
        in.positions = &scene.positions;
        in.normals = scene.HasNormals() ? &scene.normals : nullptr;
        in.faces = scene.HasFaces() ? &scene.faces : nullptr;
        in.views = fv;
        in.prototypes = &prototypes;
        in.phi = phi.rows() > 0 ? &phi : nullptr;
        say("refining " + std::to_string(n) + " vertices, " + std::to_string(c) + " classes, " +
            std::to_string(plan.views) + " views");
        r = core::Refine(in, cfg.refine);
    });
    views.clear();

    // 3. Outputs, staged and moved into place at the end.
    const core::Stopwatch write_clock;
    io::StagedOutputDir out(cfg.out_dir);
    const RefineOutputs written = WriteRefineOutputs(out, scene, r, classes.ids);

    nlohmann::json doc = io::RunRecordHeader(cfg.command_line, false);
    nlohmann::json inputs = {{"scene", io::DescribeInput(cfg.scene)},
                             {"plan", io::DescribeInput(cfg.plan)},
                             {"text", io::DescribeInput(cfg.text)},
                             {"classes", io::DescribeInput(cfg.classes)}};
    for (const std::string& p : view_paths) inputs["features"].push_back(io::DescribeInput(p));
    if (!cfg.phi.empty()) inputs["phi"] = io::DescribeInput(cfg.phi);
    doc["inputs"] = inputs;
    doc["streams_read"] = {"geometry", "backbone embeddings", "text embeddings"};
    doc["plan_scene_matches"] =
        plan.scene_crc.empty() || plan.scene_crc == inputs["scene"]["crc32"];
    doc["parameters"] = {
        {"refine", cfg.refine.ToJson()}, {"templates", k}, {"threads", cfg.threads}};
    doc["shapes"] = {{"vertices", n},
                     {"classes", c},
                     {"views", plan.views},
                     {"dim", d},
                     {"phi_dim", phi.cols()}};
    doc["classes"] = classes.names;
    doc["class_ids"] = classes.ids;
    doc.update(RefineResultJson(r));
    rep.write_s = write_clock.Seconds();
    doc["time_s"] = {{"load", rep.load_s},
                     {"tta_aggregation", r.timings.tta_s},
                     {"text_prototypes", r.timings.prototypes_s},
                     {"graphs", r.timings.graphs_s},
                     {"solve", r.timings.solve_s},
                     {"refinement_total", r.timings.tta_s + r.timings.prototypes_s +
                                              r.timings.graphs_s + r.timings.solve_s}};
    doc["summary"] = {{"mean_uncertainty", written.mean_uncertainty},
                      {"changed_fraction", written.changed_fraction}};
    doc["outputs"] = {"labels.ply", "probs.npy", "unary.npy", "run.json"};
    io::WriteJson(out.Path("run.json"), doc);
    out.Commit();

    rep.vertices = n;
    rep.classes = static_cast<int>(c);
    rep.views = plan.views;
    rep.solve = r.solve;
    rep.timings = r.timings;
    rep.mean_uncertainty = written.mean_uncertainty;
    rep.changed_fraction = written.changed_fraction;
    rep.out_dir = cfg.out_dir;
    return rep;
}

}  // namespace utto::pipelines

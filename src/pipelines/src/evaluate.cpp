#include "utto/pipelines/evaluate.hpp"

#include <spdlog/spdlog.h>

#include <filesystem>
#include <fstream>

#include "utto/core/error.hpp"
#include "utto/eval/io/ground_truth.hpp"
#include "utto/io/ply.hpp"
#include "utto/io/provenance.hpp"
#include "utto/recon/mesh_cleanup.hpp"

namespace utto::pipelines {
namespace fs = std::filesystem;
namespace {

/// The header of a PLY (up to end_header), to pick a ground-truth reader without reading twice.
std::string PlyHeader(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw core::FileError(path, "open", "cannot open file for reading");
    std::string header, line;
    while (std::getline(in, line) && header.size() < (1u << 20)) {
        header += line + "\n";
        if (line.rfind("end_header", 0) == 0) break;
    }
    return header;
}

std::string DetectGtFormat(const std::string& gt) {
    if (fs::path(gt).extension() == ".txt") return "labels";
    const std::string h = PlyHeader(gt);
    const auto face = h.find("element face");
    const auto label = h.find(" label\n");
    if (label != std::string::npos && (face == std::string::npos || label < face)) return "labels";
    if (face != std::string::npos && h.find(" category_id\n", face) != std::string::npos)
        return "matterport";
    // A damaged PLY is reported as what it is (the element or property at fault), not as an
    // unknown format: read it once through the PLY reader, which throws naming the field.
    (void)utto::io::ReadPly(gt);
    throw core::FileError(
        gt, "format",
        "cannot tell the ground-truth format (no vertex 'label', no face 'category_id'); "
        "pass --gt-format");
}

bool SamePositions(const core::Points3f& a, const core::Points3f& b) {
    return a.rows() == b.rows() && a.rows() > 0 && a == b;
}

std::string CommandLine(const std::string& pred, const std::string& gt, const EvalOptions& o,
                        const std::string& out) {
    std::string cmd = "utto eval --pred " + pred + " --gt " + gt + " --labelset " + o.label_set +
                      " --convention " + o.convention + " --max-dist " +
                      std::to_string(o.transfer.max_distance) + " --gt-format " + o.gt_format;
    if (!o.mapping.empty()) cmd += " --mapping " + o.mapping;
    cmd += " --align " + o.align;
    if (!o.run_record.empty()) cmd += " --run " + o.run_record;
    return cmd + " --out " + out;
}

// The alignment of a prediction into the reference frame (EvalOptions::align).
MeshAlignment ResolvePredictionAlignment(const std::string& pred, int64_t vertices,
                                         const EvalOptions& o) {
    if (o.align == "none" || !o.run_record.empty())
        return ResolveMeshAlignment(pred, vertices, o.align == "none" ? "none" : "run",
                                    o.run_record);
    // The scene `utto segment` was run on, named by its run.json beside the prediction.
    const std::string record = (fs::path(pred).parent_path() / "run.json").string();
    std::string scene;
    if (fs::is_regular_file(record)) {
        const nlohmann::json doc = utto::io::ReadJson(record);
        const nlohmann::json::json_pointer at("/inputs/scene/path");
        if (doc.is_object() && doc.contains(at) && doc[at].is_string())
            scene = doc[at].get<std::string>();
    }
    if (scene.empty() || !fs::is_regular_file(scene)) {
        if (o.align == "run")
            throw core::FileError(record, "inputs.scene.path",
                                  "expected the `utto segment` record of the prediction, naming an "
                                  "existing scene (--align run; "
                                  "or name the reconstruct record with --run)");
        MeshAlignment none;
        none.reason =
            "no `utto segment` record naming the scene beside the prediction: compared as written";
        return none;
    }
    return ResolveMeshAlignment(scene, vertices, o.align, "");
}

}  // namespace

void EvalOptions::Validate() const {
    eval::ParseConvention(convention, "eval.convention");
    transfer.Validate();
    if (align != "auto" && align != "run" && align != "none")
        throw core::ConfigError("eval.align = '" + align + "': expected auto, run or none");
    if (align == "none" && !run_record.empty())
        throw core::ConfigError("eval.run_record: given with align = none, which reads no record");
    if (gt_format != "auto" && gt_format != "labels" && gt_format != "scannet-aggregation" &&
        gt_format != "matterport") {
        throw core::ConfigError("eval.gt_format = '" + gt_format +
                                "': expected auto, labels, scannet-aggregation or matterport");
    }
    if ((gt_format == "scannet-aggregation" || gt_format == "matterport") && mapping.empty()) {
        throw core::ConfigError(
            "eval.mapping = '': --gt-format " + gt_format +
            " needs --mapping (scannetv2-labels.combined.tsv or category_mapping.tsv)");
    }
}

eval::io::LabelledVertices LoadGroundTruth(const std::string& gt, const eval::LabelSet& set,
                                           const EvalOptions& options) {
    const std::string format = options.gt_format == "auto" ? DetectGtFormat(gt) : options.gt_format;
    eval::io::LabelledVertices out;
    const std::string name = fs::path(gt).filename().string();
    if (format == "labels" && set.space == eval::IdSpace::kScanNet200 &&
        name.ends_with("_vh_clean_2.labels.ply")) {
        throw core::FileError(gt, "label",
                              "ScanNet's labels.ply holds NYU40 ids, not ScanNet200 ids; for " +
                                  set.name +
                                  " pass the _vh_clean_2.ply with --gt-format scannet-aggregation "
                                  "--mapping scannetv2-labels.combined.tsv");
    }
    if (format == "labels") {
        out = eval::io::ReadLabels(gt);
    } else if (format == "scannet-aggregation") {
        const std::string column = set.space == eval::IdSpace::kScanNet200 ? "id" : "nyu40id";
        out = eval::io::ReadScanNetAggregation(gt, options.mapping, column);
    } else {
        if (options.mapping.empty()) {
            throw core::ConfigError(
                "--mapping = '': a Matterport mesh needs --mapping category_mapping.tsv");
        }
        eval::io::MatterportVoteOptions vote;
        if (set.space == eval::IdSpace::kNyu40) vote.evaluated_ids = set.ids;
        out = eval::io::ReadMatterportMesh(gt, options.mapping, vote);
    }
    eval::io::CheckIds(out, set);
    return out;
}

eval::io::LabelledVertices LoadPrediction(const std::string& pred, const eval::LabelSet& set) {
    eval::io::LabelledVertices out = eval::io::ReadLabels(pred);
    eval::io::CheckIds(out, set, /*allow_no_prediction=*/true);
    return out;
}

EvalResult EvaluateLabels(const eval::io::LabelledVertices& pred,
                          const eval::io::LabelledVertices& gt, const eval::LabelSet& set,
                          const EvalOptions& options) {
    options.Validate();
    EvalResult r;
    r.label_set = set;
    r.gt_points = static_cast<int64_t>(gt.labels.size());
    r.pred_points = static_cast<int64_t>(pred.labels.size());
    if (gt.labels.empty())
        throw core::FileError(gt.source, "labels", "the ground truth has no vertices");
    if (pred.labels.empty())
        throw core::FileError(pred.source, "labels", "the prediction has no vertices");
    const bool positions = pred.positions.rows() > 0 && gt.positions.rows() > 0;
    std::vector<int32_t> transferred;
    const std::vector<int32_t>* labels = &pred.labels;
    if (positions && !SamePositions(pred.positions, gt.positions)) {
        r.transfer_mode = "nearest";
        transferred = eval::TransferLabels(gt.positions, pred.positions, pred.labels,
                                           options.transfer, &r.transfer);
        labels = &transferred;
    } else {
        if (pred.labels.size() != gt.labels.size()) {
            throw core::FileError(pred.source, "labels",
                                  std::to_string(pred.labels.size()) +
                                      " ids but the ground truth " + gt.source + " has " +
                                      std::to_string(gt.labels.size()) +
                                      " vertices (the files must share a vertex order)");
        }
        r.transfer_mode = "identity";
        r.transfer.queries = r.gt_points;
    }
    r.confusion = eval::Accumulate(gt.labels, *labels, set);
    r.metrics = eval::ComputeMetrics(r.confusion, set, eval::ParseConvention(options.convention));
    return r;
}

EvalResult RunEval(const std::string& pred, const std::string& gt, const EvalOptions& options,
                   const std::string& out) {
    options.Validate();
    if (out.empty()) throw core::ConfigError("--out = '': expected a path for metrics.json");
    const eval::LabelSet set = eval::io::ResolveLabelSet(options.label_set);
    const auto gt_labels = LoadGroundTruth(gt, set, options);
    auto pred_labels = LoadPrediction(pred, set);
    MeshAlignment alignment;
    if (pred_labels.positions.rows() > 0) {
        alignment = ResolvePredictionAlignment(pred, pred_labels.positions.rows(), options);
        if (alignment.applied) recon::TransformPoints(pred_labels.positions, alignment.transform);
    }
    EvalResult r = EvaluateLabels(pred_labels, gt_labels, set, options);
    r.alignment = alignment;
    if (!alignment.applied && r.transfer_mode == "nearest" &&
        r.transfer.missed > 0.9 * static_cast<double>(r.transfer.queries))
        spdlog::warn(
            "eval: {} of {} reference vertices lie farther than {} m from {}: are they in one "
            "frame? A prediction "
            "on a `utto reconstruct` mesh.ply is mapped by its run.json's alignment (--gt; --run)",
            r.transfer.missed, r.transfer.queries, options.transfer.max_distance, pred);
    if (r.confusion.Evaluated() == 0) {
        throw core::FileError(
            gt, "labels",
            "no vertex carries an evaluated class of " + set.name + " (nothing to score)");
    }
    nlohmann::json doc = utto::io::RunRecordHeader(
        options.command_line.empty() ? CommandLine(pred, gt, options, out) : options.command_line,
        false);
    doc["inputs"] = {{"pred", utto::io::DescribeInput(pred)}, {"gt", utto::io::DescribeInput(gt)}};
    if (!options.mapping.empty())
        doc["inputs"]["mapping"] = utto::io::DescribeInput(options.mapping);
    if (!eval::IsBuiltinLabelSet(options.label_set))
        doc["inputs"]["label_set"] = utto::io::DescribeInput(options.label_set);
    doc["streams_read"] = {"per-vertex labels", "vertex positions"};
    doc["parameters"] = {{"labelset", options.label_set},
                         {"convention", options.convention},
                         {"max_dist", options.transfer.max_distance},
                         {"gt_format", options.gt_format}};
    nlohmann::json align = {{"mode", options.run_record.empty() ? options.align : "run"},
                            {"applied", alignment.applied},
                            {"reason", alignment.reason}};
    if (!alignment.source.empty()) align["record"] = utto::io::DescribeInput(alignment.source);
    if (alignment.applied) align["matrix"] = utto::io::MatrixToJson(alignment.transform.matrix());
    doc["alignment"] = align;
    doc.update(MetricsJson(r));
    const fs::path parent = fs::absolute(out).parent_path();
    if (!fs::exists(parent)) fs::create_directories(parent);
    utto::io::WriteJson(out, doc);
    return r;
}

}  // namespace utto::pipelines

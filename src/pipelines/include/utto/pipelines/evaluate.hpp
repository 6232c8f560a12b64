#pragma once
// `utto eval`: predictions against ground truth, transferred to the reference vertices when the
// vertex sets differ, scored as docs/method.md §3 defines (one confusion matrix, both conventions).

#include <nlohmann/json.hpp>
#include <string>

#include "utto/eval/confusion.hpp"
#include "utto/eval/io/label_files.hpp"
#include "utto/eval/label_set.hpp"
#include "utto/eval/metrics.hpp"
#include "utto/eval/transfer.hpp"
#include "utto/pipelines/eval_recon.hpp"

namespace utto::pipelines {

struct EvalOptions {
    std::string label_set = "scannet20";  ///< built-in name or a label-set file
    std::string convention = "scannet";   ///< scannet | openscene
    eval::TransferOptions transfer;       ///< nearest-vertex transfer, max_distance 0.05 m
    std::string gt_format = "auto";       ///< auto | labels | scannet-aggregation | matterport
    std::string mapping;                  ///< scannetv2-labels.combined.tsv or category_mapping.tsv
    /// A prediction made on a `utto reconstruct` mesh lies in that run's frame. "auto": when the
    /// `utto segment` run.json beside the prediction names a reconstruct mesh.ply whose run.json
    /// holds a ground-truth alignment, the prediction is mapped by it (eval_recon.hpp); "run":
    /// require that; "none": compare as written.
    std::string align = "auto";
    std::string
        run_record;  ///< the reconstruct run.json to take the alignment from (implies "run")
    std::string
        command_line;  ///< recorded in metrics.json (empty: the equivalent `utto eval` line)

    /// Throws ConfigError naming the field and the violated bound.
    void Validate() const;
};

struct EvalResult {
    eval::LabelSet label_set;
    eval::ConfusionMatrix confusion;
    eval::Metrics metrics;
    std::string transfer_mode;  ///< "identity" (same vertices) or "nearest"
    eval::TransferSummary transfer;
    int64_t gt_points = 0;
    int64_t pred_points = 0;
    MeshAlignment alignment;  ///< of the prediction into the reference frame (RunEval)
};

/// Reads the ground truth `gt` in `options.gt_format` for `set` (ids validated).
eval::io::LabelledVertices LoadGroundTruth(const std::string& gt, const eval::LabelSet& set,
                                           const EvalOptions& options);

/// Reads predictions (PLY with per-vertex `label`, or one id per line), ids validated.
eval::io::LabelledVertices LoadPrediction(const std::string& pred, const eval::LabelSet& set);

/// Scores loaded labels: identity when both share the vertex set, nearest-vertex transfer when
/// both have positions, otherwise the lengths must agree (FileError naming the prediction).
EvalResult EvaluateLabels(const eval::io::LabelledVertices& pred,
                          const eval::io::LabelledVertices& gt, const eval::LabelSet& set,
                          const EvalOptions& options);

/// The metrics document: fractions in [0, 1], per-class values, the confusion matrix, the label
/// set, the convention and the point counts (provenance is added by the caller).
nlohmann::json MetricsJson(const EvalResult& result);

/// Label set and confusion matrix read back from a metrics document (for split aggregation).
struct StoredConfusion {
    eval::LabelSet label_set;
    eval::ConfusionMatrix confusion;
};
/// Parses MetricsJson output; throws FileError naming `source` on a malformed document.
StoredConfusion ReadStoredConfusion(const nlohmann::json& doc, const std::string& source);

/// `utto eval`: evaluates `pred` against `gt` and writes `out` (metrics plus provenance)
/// atomically; on any error nothing is written. Throws Error / FileError / ConfigError.
EvalResult RunEval(const std::string& pred, const std::string& gt, const EvalOptions& options,
                   const std::string& out);

}  // namespace utto::pipelines

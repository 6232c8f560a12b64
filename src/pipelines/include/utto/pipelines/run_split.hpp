#pragma once
// `utto run`: every registered method on every scene of a dataset split, per label set, scored
// against the ground truth, with deterministic shards and resumable outputs:
// OUT/<method>/<label set>/<scene>/ holds the method's outputs, metrics.json and, written last,
// DONE; OUT/<method>/<label set>/split.json sums the finished scenes' confusion matrices;
// OUT/_work/<scene>/geometry.ply is the geometry-only copy of the reference mesh that methods get;
// OUT/_runs/ keeps one run record per shard.

#include <functional>
#include <string>
#include <vector>

#include "utto/pipelines/datasets.hpp"
#include "utto/pipelines/evaluate.hpp"
#include "utto/pipelines/methods.hpp"

namespace utto::pipelines {

struct RunOptions {
    DatasetOptions data;
    std::vector<std::string> methods;     ///< registered method names
    std::vector<std::string> label_sets;  ///< empty = DefaultLabelSets(data.dataset)
    EvalOptions eval;                     ///< convention and transfer distance
    std::string out;                      ///< results folder
    int shard_index = 0;                  ///< this shard, 0 <= shard_index < shard_count
    int shard_count = 1;
    bool resume = false;  ///< skip finished scenes instead of refusing to run
    int threads = 0;      ///< passed to the methods (SceneInput::threads)
    /// Goal queries: each finished prediction is grounded (`utto ground`, into <scene>/ground/)
    /// and scored against the scene's reference (`utto eval-ground`); split.json sums the counts.
    std::vector<std::string> ground;
    std::string
        command_line;  ///< recorded in the run records (empty: the equivalent `utto run` line)

    /// Throws ConfigError naming the field.
    void Validate() const;
};

struct RunSummary {
    size_t split_scenes = 0;            ///< scenes in the whole split
    size_t shard_scenes = 0;            ///< scenes of this shard
    int done = 0;                       ///< (scene, method, label set) jobs finished now
    int skipped = 0;                    ///< jobs already finished (resume)
    int failed = 0;                     ///< jobs that threw; retried by the next --resume
    std::vector<std::string> failures;  ///< "method/labelset/scene: message"

    /// "12 done, 3 skipped, 0 failed (15 of 312 scenes in shard 0/20)".
    [[nodiscard]] std::string BriefReport() const;
};

/// A line of progress for the terminal (the app decides whether to print it).
using ProgressFunction = std::function<void(const std::string& line)>;

/// Parses "i/n" into shard_index and shard_count; throws ConfigError.
void ParseShard(const std::string& text, int* index, int* count);

/// Runs the shard. Bad options, unknown methods or label sets, and missing scene files throw before
/// anything is written; failures of single jobs are collected in the summary.
RunSummary RunSplit(const RunOptions& options, const MethodRegistry& registry,
                    const ProgressFunction& progress = {});

}  // namespace utto::pipelines

#pragma once
// The on-disk results of `utto run` and their aggregation into one confusion matrix per split:
// OUT/<method>/<label set>/<scene>/{prediction, metrics.json, DONE}. A scene counts as finished
// only when its DONE marker (written last) exists.

#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "utto/eval/confusion.hpp"
#include "utto/eval/label_set.hpp"

namespace utto::pipelines {

/// Name of the per-scene completion marker, written after everything else.
inline constexpr const char* kDoneMarker = "DONE";

/// The folder name of a label set argument: the built-in name, or a file's stem.
std::string LabelSetDirName(const std::string& label_set_arg);

/// One (dataset, method, label set) of a split, summed over its finished scenes.
struct SplitAggregate {
    std::string dataset, method;
    eval::LabelSet label_set;
    eval::ConfusionMatrix confusion;
    std::vector<std::string> scenes;  ///< finished scenes, sorted
};

using SplitKey = std::tuple<std::string, std::string, std::string>;  ///< dataset, method, label set

/// Sums the confusion matrices of every finished scene under the `out_dirs` (shards may write to
/// one folder or to several). A scene found twice counts once when both copies agree and throws
/// FileError when they differ; the label sets of one key must agree.
std::map<SplitKey, SplitAggregate> CollectFinished(const std::vector<std::string>& out_dirs);

}  // namespace utto::pipelines

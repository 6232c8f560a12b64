#pragma once
// `utto eval-ground`: the hit rate of candidate goal poses (the paper's Table 3, docs/method.md
// §4). A candidate of class c is a hit when its goal lies within hit_radius metres in the floor
// plane of a ground-truth vertex (or triangle sample) of c and in ground-truth free space: its cell
// of the reference's own navigation grid is traversable (floor under it, nothing between floor +
// floor_clearance and the robot height; the goals' grid parameters). A candidate without a goal
// (no free cell in its standoff ring) is a miss. Per class and in total: hits / candidates, and
// the share of ground-truth instances of the class (the reference's `instance` ids, else the
// connected components of its top-down cells) that received a hit. Goals on a reconstruction are
// mapped into the reference frame as `utto eval` maps labels (--align auto|run|none).

#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

namespace utto::pipelines {

struct GroundCounts {
    int64_t candidates = 0, hits = 0;
    int64_t no_goal = 0;      ///< candidates without a goal (misses)
    int64_t unreachable = 0;  ///< candidates not reachable from the start
    int64_t instances = 0, instances_hit = 0;
    [[nodiscard]] double HitRate() const;  ///< hits / candidates (NaN without candidates)
    [[nodiscard]] double Recall() const;   ///< instances_hit / instances (NaN without instances)
    void Add(const GroundCounts& other);
};

/// Counts per class (in order of first appearance) and in total, summable over scenes.
struct GroundScores {
    std::vector<std::string> classes;
    std::map<std::string, GroundCounts> per_class;
    GroundCounts total;
    void Add(const GroundScores& other);
    [[nodiscard]] nlohmann::json ToJson() const;
    /// Reads ToJson()'s document; throws FileError naming `source` and the field.
    static GroundScores FromJson(const nlohmann::json& doc, const std::string& source);
};

struct EvalGroundConfig {
    std::vector<std::string> goals;       ///< goals.json files of `utto ground`
    std::vector<std::string> gt;          ///< one reference PLY (per-vertex `label`) per goals file
    std::string label_set = "scannet20";  ///< resolves the goals' class names to reference ids
    double hit_radius = 1.0;              ///< metres in the floor plane, > 0
    std::string align = "auto";           ///< auto | run | none
    std::string run_record;               ///< the reconstruct run.json (one goals file only)
    std::string method;                   ///< the row's name in the table (default: "goals")
    std::string out;                      ///< metrics.json
    std::string command_line;

    /// Throws ConfigError naming the field and the bound.
    void Validate() const;
};

struct EvalGroundResult {
    GroundScores scores;
    nlohmann::json scenes = nlohmann::json::array();  ///< per goals file: counts, alignment
    std::string markdown;                             ///< Table 3's shape, one row
};

/// Scores every goals file against its reference and writes `out` (staged, nothing on error).
EvalGroundResult RunEvalGround(const EvalGroundConfig& config);

/// Table 3's shape: "| Method | <class> ... | Total | Hit rate | Recall |" with hits/candidates.
std::string GroundTableMarkdown(const std::vector<std::pair<std::string, GroundScores>>& rows);

/// Rows for `utto table --ground`: a folder is a `utto run --ground` folder (the `ground`
/// section of every <method>/<label set>/split.json), a file an eval-ground metrics.json.
std::vector<std::pair<std::string, GroundScores>> CollectGroundRows(
    const std::vector<std::string>& paths);

}  // namespace utto::pipelines

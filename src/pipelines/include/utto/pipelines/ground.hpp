#pragma once
// `utto ground`: semantic goal grounding on a labelled geometry-only map (docs/method.md §4, the
// paper's §4.3). Free-text queries are resolved to the map's classes by the text encoder of
// `utto segment` (cosine of the query's prototype against the class prototypes, same templates);
// each kept component of the class yields one candidate goal pose (utto::ground). Outputs, staged:
// OUT/goals.json, OUT/map.pgm + OUT/map.yaml (ROS map_server occupancy grid), OUT/goals_top.png,
// OUT/run.json. docs/grounding.md describes the formats.

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "utto/ground/grounder.hpp"
#include "utto/ground/query.hpp"

namespace utto::pipelines {

struct GroundConfig {
    std::string map;                       ///< labelled PLY (per-vertex `label`), gravity frame
    std::string classes = "scannet20";     ///< the map's classes: label set | FILE | "a,b,c"
    std::vector<std::string> queries;      ///< --query texts (may be empty strings)
    std::string goals_file;                ///< or one query per line (blank lines skipped)
    std::string text_encoder = "builtin";  ///< MakeTextEncoder spec
    std::string templates = "clip80";      ///< single|clip7|clip80|FILE, as `utto segment`
    double min_similarity = 0.5;           ///< below this best cosine a query has no match
    std::optional<Eigen::Vector2d> start;  ///< none: the first camera of the reconstruction
                                           ///< beside the map, else the largest free region
    ground::GroundOptions options;
    std::string out_dir;
    int threads = 0;
    std::string command_line;

    /// Throws ConfigError naming the field and the bound.
    void Validate() const;
    /// The parameters as run records write them.
    [[nodiscard]] nlohmann::json ToJson() const;
};

/// Parses "--start x,y"; throws ConfigError.
Eigen::Vector2d ParseStart(const std::string& text);

struct GroundedQuery {
    std::string query;
    ground::QueryMatch match;
    std::string class_name;  ///< the best class, also when below the threshold
    int class_id = -1;       ///< its id in the label set
    ground::ClassGrounding grounding;
    std::vector<std::string> notes;
};

struct GroundReport {
    std::vector<GroundedQuery> queries;
    ground::StartCell start;
    std::string start_source;  ///< "--start", "first camera of PATH", "largest free region"
    int64_t vertices = 0;
    int candidates = 0, reachable = 0;
    double read_s = 0, text_s = 0, write_s = 0, total_s = 0;
    ground::GroundTimings timings;
    std::string out_dir;
};

/// Runs the grounding; every input is checked before anything is written (nothing under OUT on
/// an error).
GroundReport RunGround(const GroundConfig& config);

/// The first camera's (x, y) of the `utto reconstruct` run behind `map`: the run.json beside the
/// map is that run's, or a `utto segment` record naming its mesh.ply; the position is the first
/// line of trajectory.txt beside the reconstruct record. `source` says which file.
std::optional<Eigen::Vector2d> FirstCameraOfReconstruction(const std::string& map,
                                                           std::string* source);

}  // namespace utto::pipelines

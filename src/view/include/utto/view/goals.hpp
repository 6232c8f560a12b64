#pragma once
// Reader of `utto ground`'s goals.json: per query its resolved class and ranked candidate goals.

#include <string>
#include <vector>

namespace utto::view {

/// One candidate goal pose of a query (gravity frame: Z up, yaw about Z from +X, radians).
struct GoalCandidate {
    int rank = 0;        ///< 1 = best
    int component = -1;  ///< component id, -1 when absent
    double area = 0.0;   ///< component area in m^2
    double x = 0, y = 0, z = 0, yaw = 0;
    bool reachable = true;
    double path_length = -1.0;  ///< metres from the start, -1 when absent
};

/// One query and its answer.
struct GroundingQuery {
    std::string query;
    std::string class_name;  ///< empty for "no match"
    int class_id = -1;
    double cosine = 0.0;
    std::string no_match;  ///< the reason when the query resolved to no class
    std::vector<GoalCandidate> candidates;
};

/// Reads OUT/goals.json: {"queries": [{"query", "class": {"name", "id", "cosine"} (or
/// "class_name"/"class_id"/"cosine"), "no_match" or "reason", "candidates": [{"rank",
/// "component", "area", "goal": {"x", "y", "z", "yaw"}, "reachable", "path_length"}]}]}.
/// Throws FileError naming the file and the field.
std::vector<GroundingQuery> ReadGoals(const std::string& path);

}  // namespace utto::view

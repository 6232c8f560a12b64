#include "utto/view/goals.hpp"

#include <nlohmann/json.hpp>

#include "utto/core/error.hpp"
#include "utto/io/provenance.hpp"

namespace utto::view {
namespace {

using nlohmann::json;

double Number(const json& j, const std::string& key, const std::string& path,
              const std::string& where, double fallback, bool required) {
    const auto it = j.find(key);
    if (it == j.end() || it->is_null()) {
        if (required) throw core::FileError(path, where + "." + key, "missing; expected a number");
        return fallback;
    }
    if (!it->is_number())
        throw core::FileError(path, where + "." + key, "expected a number, found " + it->dump());
    return it->get<double>();
}

std::string Text(const json& j, const std::string& key, const std::string& path,
                 const std::string& where) {
    const auto it = j.find(key);
    if (it == j.end() || it->is_null()) return {};
    if (!it->is_string())
        throw core::FileError(path, where + "." + key, "expected a string, found " + it->dump());
    return it->get<std::string>();
}

GoalCandidate ReadCandidate(const json& c, const std::string& path, const std::string& where,
                            int rank) {
    if (!c.is_object()) throw core::FileError(path, where, "expected an object");
    GoalCandidate g;
    g.rank = static_cast<int>(Number(c, "rank", path, where, rank, false));
    g.component = static_cast<int>(Number(c, "component", path, where, -1, false));
    g.area = Number(c, "area", path, where, 0.0, false);
    const auto goal = c.find("goal");
    if (goal == c.end() || !goal->is_object())
        throw core::FileError(path, where + ".goal", "missing; expected {x, y, z, yaw}");
    const std::string gw = where + ".goal";
    g.x = Number(*goal, "x", path, gw, 0, true);
    g.y = Number(*goal, "y", path, gw, 0, true);
    g.z = Number(*goal, "z", path, gw, 0, false);
    g.yaw = Number(*goal, "yaw", path, gw, 0, true);
    if (const auto r = c.find("reachable"); r != c.end() && !r->is_null()) {
        if (!r->is_boolean())
            throw core::FileError(path, where + ".reachable", "expected true or false");
        g.reachable = r->get<bool>();
    }
    g.path_length = Number(c, "path_length", path, where, -1.0, false);
    return g;
}

}  // namespace

std::vector<GroundingQuery> ReadGoals(const std::string& path) {
    const json doc = io::ReadJson(path);
    const auto qs = doc.find("queries");
    if (!doc.is_object() || qs == doc.end() || !qs->is_array())
        throw core::FileError(path, "queries", "missing; expected an array of queries");
    std::vector<GroundingQuery> out;
    for (size_t i = 0; i < qs->size(); ++i) {
        const json& q = (*qs)[i];
        const std::string where = "queries[" + std::to_string(i) + "]";
        if (!q.is_object()) throw core::FileError(path, where, "expected an object");
        GroundingQuery g;
        if (!q.contains("query") || !q["query"].is_string())
            throw core::FileError(path, where + ".query", "missing; expected the query text");
        g.query = q["query"].get<std::string>();
        if (const auto c = q.find("class"); c != q.end() && c->is_object()) {
            g.class_name = Text(*c, "name", path, where + ".class");
            g.class_id = static_cast<int>(Number(*c, "id", path, where + ".class", -1, false));
            g.cosine = Number(*c, "cosine", path, where + ".class", 0, false);
        } else {
            g.class_name = c != q.end() && c->is_string() ? c->get<std::string>()
                                                          : Text(q, "class_name", path, where);
            g.class_id = static_cast<int>(Number(q, "class_id", path, where, -1, false));
            g.cosine = Number(q, "cosine", path, where, 0, false);
        }
        g.no_match = Text(q, "no_match", path, where);
        if (g.no_match.empty()) g.no_match = Text(q, "reason", path, where);
        if (const auto cs = q.find("candidates"); cs != q.end() && !cs->is_null()) {
            if (!cs->is_array())
                throw core::FileError(path, where + ".candidates", "expected an array");
            for (size_t k = 0; k < cs->size(); ++k) {
                g.candidates.push_back(
                    ReadCandidate((*cs)[k], path, where + ".candidates[" + std::to_string(k) + "]",
                                  static_cast<int>(k) + 1));
            }
        }
        if (g.class_name.empty() && g.no_match.empty() && g.candidates.empty())
            g.no_match = "no match";
        out.push_back(std::move(g));
    }
    return out;
}

}  // namespace utto::view

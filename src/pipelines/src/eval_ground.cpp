#include "utto/pipelines/eval_ground.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <set>

#include "utto/core/error.hpp"
#include "utto/eval/io/label_files.hpp"
#include "utto/ground/components.hpp"
#include "utto/ground/grid.hpp"
#include "utto/io/atomic_file.hpp"
#include "utto/io/ply.hpp"
#include "utto/io/provenance.hpp"
#include "utto/pipelines/eval_recon.hpp"

namespace utto::pipelines {
namespace fs = std::filesystem;
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

nlohmann::json CountsJson(const GroundCounts& c) {
    auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); };
    return {{"candidates", c.candidates},       {"hits", c.hits},
            {"hit_rate", num(c.HitRate())},     {"no_goal", c.no_goal},
            {"unreachable", c.unreachable},     {"instances", c.instances},
            {"instances_hit", c.instances_hit}, {"recall", num(c.Recall())}};
}

GroundCounts CountsFromJson(const nlohmann::json& j, const std::string& source,
                            const std::string& field) {
    GroundCounts c;
    auto get = [&](const char* key, int64_t* v) {
        if (!j.is_object() || !j.contains(key) || !j[key].is_number_integer())
            throw core::FileError(source, field + "." + key, "expected an integer count");
        *v = j[key].get<int64_t>();
    };
    get("candidates", &c.candidates);
    get("hits", &c.hits);
    get("no_goal", &c.no_goal);
    get("unreachable", &c.unreachable);
    get("instances", &c.instances);
    get("instances_hit", &c.instances_hit);
    return c;
}

/// Reads a required member of a goals.json, naming the file and the field.
const nlohmann::json& Member(const nlohmann::json& j, const std::string& key,
                             const std::string& source, const std::string& where) {
    if (!j.is_object() || !j.contains(key))
        throw core::FileError(source, where + key, "missing (expected a `utto ground` goals.json)");
    return j[key];
}

double NumberAt(const nlohmann::json& j, const std::string& key, const std::string& source,
                const std::string& where) {
    const nlohmann::json& v = Member(j, key, source, where);
    if (!v.is_number()) throw core::FileError(source, where + key, "expected a number");
    return v.get<double>();
}

/// The alignment of a map into the reference frame, as `utto eval` maps a prediction: through
/// the `utto segment` record beside the map to the reconstruction it segmented.
MeshAlignment ResolveMapAlignment(const std::string& map, int64_t vertices,
                                  const EvalGroundConfig& o) {
    if (o.align == "none" || !o.run_record.empty())
        return ResolveMeshAlignment(map, vertices, o.align == "none" ? "none" : "run",
                                    o.run_record);
    const std::string record = (fs::path(map).parent_path() / "run.json").string();
    std::string scene;
    if (fs::is_regular_file(record)) {
        const nlohmann::json doc = io::ReadJson(record);
        const nlohmann::json::json_pointer at("/inputs/scene/path");
        if (doc.is_object() && doc.contains(at) && doc[at].is_string())
            scene = doc[at].get<std::string>();
    }
    if (scene.empty() || !fs::is_regular_file(scene)) {
        if (o.align == "run")
            throw core::FileError(
                record, "inputs.scene.path",
                "expected the `utto segment` record of the map, naming an existing scene "
                "(--align run; or name the reconstruct record with --run)");
        MeshAlignment none;
        none.reason =
            "no `utto segment` record naming the scene beside the map: compared as written";
        return none;
    }
    return ResolveMeshAlignment(scene, vertices, o.align, "");
}

/// One goals file against one reference.
GroundScores ScoreScene(const std::string& goals_path, const std::string& gt_path,
                        const eval::LabelSet& set, const EvalGroundConfig& o,
                        nlohmann::json* scene) {
    const nlohmann::json doc = io::ReadJson(goals_path);
    const nlohmann::json& map = Member(doc, "map", goals_path, "");
    const nlohmann::json& map_path = Member(map, "path", goals_path, "map.");
    if (!map_path.is_string()) throw core::FileError(goals_path, "map.path", "expected a string");
    const auto vertices = static_cast<int64_t>(NumberAt(map, "vertices", goals_path, "map."));
    const nlohmann::json& p = Member(doc, "parameters", goals_path, "");
    ground::GroundOptions g;
    g.cell = NumberAt(p, "cell", goals_path, "parameters.");
    g.robot_radius = NumberAt(p, "robot_radius", goals_path, "parameters.");
    g.robot_height = NumberAt(p, "robot_height", goals_path, "parameters.");
    g.floor_clearance = NumberAt(p, "floor_clearance", goals_path, "parameters.");
    g.floor_tolerance = NumberAt(p, "floor_tolerance", goals_path, "parameters.");
    g.floor_bin = NumberAt(p, "floor_bin", goals_path, "parameters.");
    g.floor_share = NumberAt(p, "floor_share", goals_path, "parameters.");
    try {
        g.Validate();
    } catch (const core::ConfigError& e) {
        throw core::FileError(goals_path, "parameters", e.what());
    }
    const nlohmann::json& queries = Member(doc, "queries", goals_path, "");
    if (!queries.is_array()) throw core::FileError(goals_path, "queries", "expected an array");

    const MeshAlignment align = ResolveMapAlignment(map_path.get<std::string>(), vertices, o);

    // The reference: labels, instances, its own floor and grid.
    const core::Scene gt = io::ReadPly(gt_path);
    if (gt.NumVertices() == 0) throw core::FileError(gt_path, "element vertex", "no vertices");
    const auto label_it = gt.scalars.find("label");
    if (label_it == gt.scalars.end())
        throw core::FileError(gt_path, "vertex label", "expected a per-vertex 'label' property");
    std::vector<int32_t> labels(label_it->second.begin(), label_it->second.end());
    const ground::MapSamples samples = ground::SampleMap(gt, labels, {}, 0.5 * g.cell);
    const ground::FloorEstimate ref_floor = ground::EstimateFloor(gt, g);
    const ground::NavigationGrid grid = ground::BuildNavigationGrid(samples, ref_floor.z, g);
    std::vector<int32_t> instance;  // per sample
    const auto inst_it = gt.scalars.find("instance");
    if (inst_it != gt.scalars.end()) {
        const std::vector<int32_t> ids(inst_it->second.begin(), inst_it->second.end());
        instance = ground::SampleMap(gt, ids, {}, 0.5 * g.cell).label;
    }

    GroundScores scores;
    std::map<std::string, std::set<int64_t>> hit_instances;
    std::map<std::string, std::set<int64_t>> all_instances;
    nlohmann::json unmatched = nlohmann::json::array();
    const double r2 = o.hit_radius * o.hit_radius;
    for (size_t qi = 0; qi < queries.size(); ++qi) {
        const nlohmann::json& q = queries[qi];
        const std::string where = "queries[" + std::to_string(qi) + "].";
        if (!Member(q, "matched", goals_path, where).get<bool>()) {
            unmatched.push_back(q.value("query", ""));
            continue;
        }
        const nlohmann::json& name_j = Member(q, "class", goals_path, where);
        if (!name_j.is_string())
            throw core::FileError(goals_path, where + "class", "expected a string");
        const std::string name = name_j.get<std::string>();
        int gt_id = std::numeric_limits<int>::min();
        for (size_t c = 0; c < set.names.size(); ++c)
            if (set.names[c] == name) gt_id = set.ids[c];
        if (!scores.per_class.count(name)) scores.classes.push_back(name);
        GroundCounts& counts = scores.per_class[name];
        // The class's reference samples and their instances (ids, else top-down components).
        std::vector<size_t> mine;
        for (size_t k = 0; k < samples.Size(); ++k)
            if (samples.label[k] == gt_id) mine.push_back(k);
        std::vector<int64_t> inst(mine.size(), 0);
        if (!instance.empty()) {
            for (size_t m = 0; m < mine.size(); ++m) inst[m] = instance[mine[m]];
        } else if (!mine.empty()) {
            ground::GroundOptions raw = g;
            raw.open_cells = raw.close_cells = 0;
            raw.min_component_area = 0;
            raw.min_confidence = -1e300;
            const ground::ClassMaskResult comps =
                ground::ExtractClassComponents(samples, grid, gt_id, raw);
            std::map<int32_t, int64_t> cell_comp;
            for (const auto& k : comps.kept)
                for (const int32_t c : k.cells) cell_comp[c] = k.id;
            for (size_t m = 0; m < mine.size(); ++m) inst[m] = cell_comp[grid.sample_cell[mine[m]]];
        }
        all_instances[name].insert(inst.begin(), inst.end());
        const nlohmann::json& cands = Member(q, "candidates", goals_path, where);
        for (const nlohmann::json& c : cands) {
            ++counts.candidates;
            if (!c.value("reachable", false)) ++counts.unreachable;
            if (!c.contains("goal") || c["goal"].is_null()) {
                ++counts.no_goal;
                continue;
            }
            const nlohmann::json& goal = c["goal"];
            Eigen::Vector3d pos(NumberAt(goal, "x", goals_path, where + "goal."),
                                NumberAt(goal, "y", goals_path, where + "goal."),
                                NumberAt(goal, "z", goals_path, where + "goal."));
            if (align.applied) pos = align.transform * pos;
            const Eigen::Vector2i cell = grid.frame.CellOf(pos.x(), pos.y());
            const bool in_free =
                grid.frame.Contains(cell.x(), cell.y()) &&
                grid.traversable[static_cast<size_t>(grid.frame.Index(cell.x(), cell.y()))];
            bool near = false;
            for (size_t m = 0; m < mine.size(); ++m) {
                const double dx = samples.x[mine[m]] - pos.x(), dy = samples.y[mine[m]] - pos.y();
                if (dx * dx + dy * dy <= r2) {
                    near = true;
                    if (in_free) hit_instances[name].insert(inst[m]);
                }
            }
            if (near && in_free) ++counts.hits;
        }
    }
    for (const std::string& name : scores.classes) {
        GroundCounts& c = scores.per_class[name];
        c.instances = static_cast<int64_t>(all_instances[name].size());
        c.instances_hit = static_cast<int64_t>(hit_instances[name].size());
        scores.total.Add(c);
    }
    nlohmann::json al = {{"mode", o.run_record.empty() ? o.align : "run"},
                         {"applied", align.applied},
                         {"reason", align.reason}};
    if (!align.source.empty()) al["record"] = io::DescribeInput(align.source);
    if (align.applied) al["matrix"] = io::MatrixToJson(align.transform.matrix());
    *scene = {{"goals", io::DescribeInput(goals_path)},
              {"gt", io::DescribeInput(gt_path)},
              {"alignment", al},
              {"reference_floor_z", ref_floor.z},
              {"unmatched_queries", unmatched},
              {"scores", scores.ToJson()}};
    return scores;
}

std::string Percent(double v) {
    if (!std::isfinite(v)) return "–";
    char buf[32];
    std::snprintf(buf, sizeof(buf), "%.1f%%", 100.0 * v);
    return buf;
}

}  // namespace

double GroundCounts::HitRate() const {
    return candidates > 0 ? static_cast<double>(hits) / static_cast<double>(candidates) : kNaN;
}

double GroundCounts::Recall() const {
    return instances > 0 ? static_cast<double>(instances_hit) / static_cast<double>(instances)
                         : kNaN;
}

void GroundCounts::Add(const GroundCounts& o) {
    candidates += o.candidates;
    hits += o.hits;
    no_goal += o.no_goal;
    unreachable += o.unreachable;
    instances += o.instances;
    instances_hit += o.instances_hit;
}

void GroundScores::Add(const GroundScores& o) {
    for (const std::string& name : o.classes) {
        if (!per_class.count(name)) classes.push_back(name);
        per_class[name].Add(o.per_class.at(name));
    }
    total.Add(o.total);
}

nlohmann::json GroundScores::ToJson() const {
    nlohmann::json per = nlohmann::json::array();
    for (const std::string& name : classes) {
        nlohmann::json row = CountsJson(per_class.at(name));
        row["class"] = name;
        per.push_back(row);
    }
    return {{"classes", per}, {"total", CountsJson(total)}};
}

GroundScores GroundScores::FromJson(const nlohmann::json& doc, const std::string& source) {
    GroundScores s;
    if (!doc.is_object() || !doc.contains("classes") || !doc["classes"].is_array())
        throw core::FileError(source, "ground.classes", "expected an array of per-class counts");
    for (size_t i = 0; i < doc["classes"].size(); ++i) {
        const nlohmann::json& row = doc["classes"][i];
        const std::string field = "ground.classes[" + std::to_string(i) + "]";
        if (!row.contains("class") || !row["class"].is_string())
            throw core::FileError(source, field + ".class", "expected the class name");
        const std::string name = row["class"].get<std::string>();
        if (!s.per_class.count(name)) s.classes.push_back(name);
        s.per_class[name].Add(CountsFromJson(row, source, field));
    }
    if (!doc.contains("total")) throw core::FileError(source, "ground.total", "missing");
    s.total = CountsFromJson(doc["total"], source, "ground.total");
    return s;
}

void EvalGroundConfig::Validate() const {
    if (goals.empty()) throw core::ConfigError("--goals: at least one goals.json is needed");
    if (goals.size() != gt.size())
        throw core::ConfigError("--gt: one reference per --goals expected (" +
                                std::to_string(goals.size()) + " goals, " +
                                std::to_string(gt.size()) + " references)");
    if (!(hit_radius > 0) || !std::isfinite(hit_radius))
        throw core::ConfigError("eval_ground.hit_radius = " + std::to_string(hit_radius) +
                                ": must be > 0");
    if (align != "auto" && align != "run" && align != "none")
        throw core::ConfigError("eval_ground.align = '" + align + "': expected auto, run or none");
    if (!run_record.empty() && align == "none")
        throw core::ConfigError(
            "eval_ground.run_record: given with align = none, which reads no record");
    if (!run_record.empty() && goals.size() != 1)
        throw core::ConfigError(
            "--run: names the record of one reconstruction; give one --goals with it");
    if (out.empty()) throw core::ConfigError("--out: required");
}

EvalGroundResult RunEvalGround(const EvalGroundConfig& o) {
    o.Validate();
    const eval::LabelSet set = eval::io::ResolveLabelSet(o.label_set);
    EvalGroundResult r;
    for (size_t i = 0; i < o.goals.size(); ++i) {
        nlohmann::json scene;
        r.scores.Add(ScoreScene(o.goals[i], o.gt[i], set, o, &scene));
        r.scenes.push_back(scene);
    }
    const std::string name = o.method.empty() ? "goals" : o.method;
    r.markdown = GroundTableMarkdown({{name, r.scores}});
    nlohmann::json doc = io::RunRecordHeader(o.command_line, false);
    doc["method"] = name;
    doc["parameters"] = {{"labelset", o.label_set},
                         {"hit_radius", o.hit_radius},
                         {"align", o.align},
                         {"free_space", "the reference grid's traversable cells"}};
    doc["scenes"] = r.scenes;
    doc["ground"] = r.scores.ToJson();
    doc["table_markdown"] = r.markdown;
    const fs::path out(o.out);
    if (!out.parent_path().empty()) fs::create_directories(out.parent_path());
    io::WriteJson(o.out, doc);
    return r;
}

std::string GroundTableMarkdown(const std::vector<std::pair<std::string, GroundScores>>& rows) {
    std::vector<std::string> classes;
    for (const auto& row : rows)
        for (const std::string& c : row.second.classes)
            if (std::find(classes.begin(), classes.end(), c) == classes.end()) classes.push_back(c);
    std::string md = "| Method |", rule = "|---|";
    for (const std::string& c : classes) {
        md += " " + c + " |";
        rule += "---:|";
    }
    md += " Total | Hit rate | Recall |\n" + rule + "---:|---:|---:|\n";
    auto cell = [](const GroundCounts& c) {
        return std::to_string(c.hits) + "/" + std::to_string(c.candidates);
    };
    for (const auto& [name, s] : rows) {
        md += "| " + name + " |";
        for (const std::string& c : classes) {
            const auto it = s.per_class.find(c);
            md += " " + (it == s.per_class.end() ? std::string("–") : cell(it->second)) + " |";
        }
        md += " " + cell(s.total) + " | " + Percent(s.total.HitRate()) + " | " +
              Percent(s.total.Recall()) + " |\n";
    }
    return md;
}

std::vector<std::pair<std::string, GroundScores>> CollectGroundRows(
    const std::vector<std::string>& paths) {
    std::vector<std::pair<std::string, GroundScores>> rows;
    for (const std::string& p : paths) {
        if (fs::is_regular_file(p)) {
            const nlohmann::json doc = io::ReadJson(p);
            if (!doc.is_object() || !doc.contains("ground"))
                throw core::FileError(p, "ground", "expected a `utto eval-ground` metrics file");
            rows.emplace_back(doc.value("method", fs::path(p).stem().string()),
                              GroundScores::FromJson(doc["ground"], p));
            continue;
        }
        if (!fs::is_directory(p))
            throw core::FileError(p, "path", "neither a run folder nor a metrics file");
        std::vector<fs::path> splits;
        for (const auto& method : fs::directory_iterator(p)) {
            if (!method.is_directory()) continue;
            for (const auto& set : fs::directory_iterator(method.path())) {
                if (fs::is_regular_file(set.path() / "split.json"))
                    splits.push_back(set.path() / "split.json");
            }
        }
        std::sort(splits.begin(), splits.end());
        for (const fs::path& s : splits) {
            const nlohmann::json doc = io::ReadJson(s.string());
            if (!doc.is_object() || !doc.contains("ground")) continue;
            const std::string set = s.parent_path().filename().string();
            rows.emplace_back(
                doc.value("method", s.parent_path().parent_path().filename().string()) +
                    (set == "scannet20" ? "" : " (" + set + ")"),
                GroundScores::FromJson(doc["ground"], s.string()));
        }
    }
    if (rows.empty())
        throw core::FileError(
            paths.empty() ? std::string("utto table --ground") : paths.front(), "ground",
            "no grounding results (run `utto run --ground ...` or `utto eval-ground`)");
    return rows;
}

}  // namespace utto::pipelines

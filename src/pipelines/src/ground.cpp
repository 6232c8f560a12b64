#include "utto/pipelines/ground.hpp"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "utto/core/error.hpp"
#include "utto/core/stopwatch.hpp"
#include "utto/ground/render.hpp"
#include "utto/io/atomic_file.hpp"
#include "utto/io/ply.hpp"
#include "utto/io/provenance.hpp"
#include "utto/models/prompt_templates.hpp"
#include "utto/models/text_encoder.hpp"
#include "utto/pipelines/segment.hpp"
#include "utto/pipelines/threading.hpp"
#include "utto/render/top_view.hpp"

namespace utto::pipelines {
namespace fs = std::filesystem;
namespace {

std::string Trim(const std::string& s) {
    const size_t a = s.find_first_not_of(" \t\r\n"), b = s.find_last_not_of(" \t\r\n");
    return a == std::string::npos ? std::string() : s.substr(a, b - a + 1);
}

std::vector<std::string> ReadQueries(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw core::FileError(path, "open", "cannot open the goals file for reading");
    std::vector<std::string> out;
    std::string line;
    while (std::getline(in, line)) {
        const std::string q = Trim(line);
        if (!q.empty()) out.push_back(q);
    }
    if (out.empty())
        throw core::FileError(path, "queries", "expected one query per line, found none");
    return out;
}

/// The map's geometry, labels and confidences; FileError names the map and the field.
struct LabelledMap {
    core::Scene scene;
    std::vector<int32_t> labels;
    std::vector<float> confidence;
};

LabelledMap ReadLabelledMap(const std::string& path) {
    LabelledMap m;
    m.scene = io::ReadPly(path);
    core::Scene& s = m.scene;
    if (s.NumVertices() == 0)
        throw core::FileError(path, "element vertex", "the map has no vertices");
    if (!s.positions.allFinite())
        throw core::FileError(path, "vertex x/y/z", "contains NaN or Inf");
    const auto label = s.scalars.find("label");
    if (label == s.scalars.end()) {
        throw core::FileError(
            path, "vertex label",
            "expected a per-vertex 'label' property (a `utto segment` labels.ply or a "
            "labelled ground-truth mesh)");
    }
    m.labels.reserve(label->second.size());
    for (const double v : label->second) {
        if (!std::isfinite(v) || v != std::floor(v) || std::abs(v) > 2e9)
            throw core::FileError(path, "vertex label", "expected integer ids");
        m.labels.push_back(static_cast<int32_t>(v));
    }
    if (const auto c = s.scalars.find("confidence"); c != s.scalars.end()) {
        for (const double v : c->second) {
            if (!std::isfinite(v))
                throw core::FileError(path, "vertex confidence", "contains NaN or Inf");
            m.confidence.push_back(static_cast<float>(v));
        }
    }
    s.scalars.clear();
    s.normals.resize(0, 3);
    return m;
}

bool IsReconstructRecord(const nlohmann::json& doc) {
    return doc.is_object() && doc.value("tool", "") == "utto" && doc.contains("tracking") &&
           doc.contains("mesh");
}

nlohmann::json Number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

nlohmann::json CandidateJson(const ground::Candidate& c, const ground::ClassComponent& k,
                             int number, int rank) {
    nlohmann::json j = {{"number", number},
                        {"rank", rank},
                        {"component", k.id},
                        {"area_m2", k.area_m2},
                        {"mean_confidence", k.mean_confidence},
                        {"score", k.Score()},
                        {"cells", k.cells.size()},
                        {"centroid", {k.centroid.x(), k.centroid.y(), k.centroid.z()}},
                        {"bbox",
                         {{"min", {k.box_min.x(), k.box_min.y(), k.box_min.z()}},
                          {"max", {k.box_max.x(), k.box_max.y(), k.box_max.z()}}}},
                        {"reachable", c.reachable},
                        {"path_length", Number(c.path_length)},
                        {"reason", c.reason}};
    if (c.goal) {
        j["goal"] = {{"x", c.goal->x}, {"y", c.goal->y}, {"z", c.goal->z}, {"yaw", c.goal->yaw}};
        j["standoff_m"] = c.goal->standoff_m;
    } else {
        j["goal"] = nullptr;
    }
    return j;
}

/// map.pgm + map.yaml in ROS map_server's convention: row 0 of the image is the largest y, the
/// origin is the lower-left pixel's corner, negate 0; occupied 0 (p = 1 > 0.65), free 254
/// (p = 0.004 < 0.196), unknown 205 (p = 0.196, neither).
void WriteOccupancy(const io::StagedOutputDir& out, const ground::NavigationGrid& g) {
    const ground::GridFrame& f = g.frame;
    io::WriteFileAtomic(out.Path("map.pgm"), [&](std::ostream& os) {
        os << "P5\n# utto ground: free 254, occupied 0, unknown 205\n"
           << f.width << " " << f.height << "\n255\n";
        std::string row(static_cast<size_t>(f.width), '\0');
        for (int j = f.height - 1; j >= 0; --j) {
            for (int i = 0; i < f.width; ++i) {
                const auto c = static_cast<size_t>(f.Index(i, j));
                row[static_cast<size_t>(i)] =
                    static_cast<char>(g.occupied[c] ? 0 : (g.traversable[c] ? 254 : 205));
            }
            os.write(row.data(), static_cast<std::streamsize>(row.size()));
        }
    });
    std::ostringstream yaml;
    yaml.precision(17);
    yaml << "image: map.pgm\nmode: trinary\nresolution: " << f.cell << "\norigin: [" << f.x0 << ", "
         << f.y0 << ", 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
    io::WriteTextAtomic(out.Path("map.yaml"), yaml.str());
}

}  // namespace

void GroundConfig::Validate() const {
    if (map.empty()) throw core::ConfigError("--map: required");
    if (out_dir.empty()) throw core::ConfigError("--out: required");
    if (queries.empty() == goals_file.empty())
        throw core::ConfigError("--query / --goals: give one or more --query, or one --goals FILE");
    if (!std::isfinite(min_similarity) || min_similarity < -1 || min_similarity > 1)
        throw core::ConfigError("ground.min_similarity = " + std::to_string(min_similarity) +
                                ": must be in [-1, 1]");
    if (start && !start->allFinite()) throw core::ConfigError("--start: must be finite");
    options.Validate();
}

nlohmann::json GroundConfig::ToJson() const {
    const ground::GroundOptions& o = options;
    return {{"classes", classes},
            {"text_encoder", text_encoder},
            {"templates", templates},
            {"min_similarity", min_similarity},
            {"cell", o.cell},
            {"robot_radius", o.robot_radius},
            {"robot_height", o.robot_height},
            {"floor_clearance", o.floor_clearance},
            {"floor_tolerance", o.floor_tolerance},
            {"floor_bin", o.floor_bin},
            {"floor_share", o.floor_share},
            {"standoff", {o.standoff_min, o.standoff_max}},
            {"min_confidence", o.min_confidence},
            {"min_component_area", o.min_component_area},
            {"open_cells", o.open_cells},
            {"close_cells", o.close_cells},
            {"start_snap", o.start_snap},
            {"start", start ? nlohmann::json({start->x(), start->y()}) : nlohmann::json()},
            {"threads", threads}};
}

Eigen::Vector2d ParseStart(const std::string& text) {
    const size_t comma = text.find(',');
    Eigen::Vector2d v;
    auto parse = [](std::string s, double* out) {
        s = Trim(s);
        const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), *out);
        return !s.empty() && ec == std::errc() && p == s.data() + s.size() && std::isfinite(*out);
    };
    if (comma == std::string::npos || !parse(text.substr(0, comma), &v.x()) ||
        !parse(text.substr(comma + 1), &v.y()))
        throw core::ConfigError("--start = '" + text + "': expected x,y in metres, e.g. 1.5,-0.2");
    return v;
}

std::optional<Eigen::Vector2d> FirstCameraOfReconstruction(const std::string& map,
                                                           std::string* source) {
    fs::path record = fs::path(map).parent_path() / "run.json";
    if (!fs::is_regular_file(record)) return std::nullopt;
    nlohmann::json doc = io::ReadJson(record.string());
    if (!IsReconstructRecord(doc)) {
        const nlohmann::json::json_pointer at("/inputs/scene/path");
        if (!doc.is_object() || !doc.contains(at) || !doc[at].is_string()) return std::nullopt;
        record = fs::path(doc[at].get<std::string>()).parent_path() / "run.json";
        if (!fs::is_regular_file(record)) return std::nullopt;
        doc = io::ReadJson(record.string());
        if (!IsReconstructRecord(doc)) return std::nullopt;
    }
    const fs::path traj = record.parent_path() / "trajectory.txt";
    std::ifstream in(traj);
    if (!in)
        throw core::FileError(traj.string(), "open", "the reconstruction's trajectory is missing");
    std::string line;
    while (std::getline(in, line)) {
        if (Trim(line).empty() || Trim(line)[0] == '#') continue;
        std::istringstream ss(line);
        double t = 0, x = 0, y = 0;
        if (!(ss >> t >> x >> y) || !std::isfinite(x) || !std::isfinite(y))
            throw core::FileError(traj.string(), "line 1",
                                  "expected 'timestamp tx ty tz qx qy qz qw'");
        if (source) *source = "first camera of " + traj.string();
        return Eigen::Vector2d(x, y);
    }
    throw core::FileError(traj.string(), "poses", "the trajectory is empty");
}

GroundReport RunGround(const GroundConfig& cfg) {
    cfg.Validate();
    core::Stopwatch total, watch;
    GroundReport rep;
    // 1. Inputs, all checked before anything is written.
    const eval::LabelSet set = ResolveSegmentClasses(cfg.classes);
    const std::vector<std::string> queries =
        cfg.goals_file.empty() ? cfg.queries : ReadQueries(cfg.goals_file);
    const std::vector<std::string> templates = models::ResolveTemplates(cfg.templates);
    LabelledMap map;
    RunInArena(cfg.threads, [&] { map = ReadLabelledMap(cfg.map); });
    std::optional<Eigen::Vector2d> start = cfg.start;
    rep.start_source = "--start";
    if (!start) {
        start = FirstCameraOfReconstruction(cfg.map, &rep.start_source);
        if (!start) rep.start_source = "largest free region";
    }
    rep.read_s = watch.Lap();

    // 2. Queries to classes.
    const auto encoder = models::MakeTextEncoder(cfg.text_encoder);
    const core::MatrixXfR prototypes = encoder->Encode(set.names, templates).Prototypes();
    for (const std::string& text : queries) {
        GroundedQuery q;
        q.query = text;
        if (Trim(text).empty()) {
            q.match.reason = "empty query";
        } else {
            try {
                const models::TextEmbeddings e = encoder->Encode({Trim(text)}, templates);
                q.notes = e.notes;
                q.match = ground::MatchQuery(e.Prototypes().row(0), prototypes, set.names,
                                             cfg.min_similarity);
            } catch (const core::Error& e) {
                q.match.reason = std::string("the text encoder cannot embed it: ") + e.what();
            }
        }
        if (q.match.class_index >= 0) {
            q.class_name = set.names[static_cast<size_t>(q.match.class_index)];
            q.class_id = set.ids[static_cast<size_t>(q.match.class_index)];
        }
        rep.queries.push_back(std::move(q));
    }
    rep.text_s = watch.Lap();

    // 3. Grid, start, components and goals.
    std::optional<ground::Grounder> grounder;
    RunInArena(cfg.threads, [&] {
        grounder.emplace(map.scene, map.labels, map.confidence, cfg.options, start);
        for (GroundedQuery& q : rep.queries) {
            if (!q.match.matched) continue;
            q.grounding = grounder->Ground(q.class_id);
            if (q.grounding.mask.class_samples == 0)
                q.notes.push_back("the map has no vertex of class '" + q.class_name + "'");
            for (const auto& c : q.grounding.candidates) {
                ++rep.candidates;
                rep.reachable += c.reachable ? 1 : 0;
            }
        }
    });
    rep.start = grounder->start();
    rep.timings = grounder->timings();
    rep.vertices = map.scene.NumVertices();
    watch.Restart();

    // 4. Outputs, staged.
    io::StagedOutputDir out(cfg.out_dir);
    const ground::NavigationGrid& grid = grounder->grid();
    const ground::GridFrame& f = grid.frame;
    nlohmann::json doc = io::RunRecordHeader(cfg.command_line, false);
    doc["map"] = {{"path", cfg.map},
                  {"vertices", rep.vertices},
                  {"frame",
                   "the map's own (Z up); x, y, z in metres, yaw in radians from +X "
                   "towards +Y"},
                  {"floor_z", grid.floor_z},
                  {"floor_found", grounder->floor().found}};
    doc["grid"] = {{"cell", f.cell},
                   {"origin", {f.x0, f.y0}},
                   {"width", f.width},
                   {"height", f.height},
                   {"free_cells", grid.CountFree()}};
    nlohmann::json start_json = {{"source", rep.start_source}, {"reason", rep.start.reason}};
    if (rep.start.given)
        start_json["requested"] = {rep.start.requested.x(), rep.start.requested.y()};
    if (rep.start.cell >= 0) {
        const Eigen::Vector2d c = f.Center(rep.start.cell);
        start_json["x"] = c.x();
        start_json["y"] = c.y();
        start_json["snapped_m"] = rep.start.snapped_m;
    }
    doc["start"] = start_json;
    doc["parameters"] = cfg.ToJson();
    doc["labelset"] = set.name;
    nlohmann::json qs = nlohmann::json::array();
    std::vector<ground::DrawnClass> drawn;
    int number = 1;
    for (const GroundedQuery& q : rep.queries) {
        nlohmann::json j = {
            {"query", q.query},
            {"matched", q.match.matched},
            {"class", q.class_name.empty() ? nlohmann::json() : nlohmann::json(q.class_name)},
            {"class_id", q.class_id >= 0 ? nlohmann::json(q.class_id) : nlohmann::json()},
            {"cosine",
             q.match.class_index >= 0 ? nlohmann::json(q.match.cosine) : nlohmann::json()},
            {"reason", q.match.matched ? "" : "no match: " + q.match.reason},
            {"notes", q.notes}};
        nlohmann::json cands = nlohmann::json::array();
        if (q.match.matched) {
            const auto& m = q.grounding.mask;
            j["components"] = {{"kept", m.kept.size()},
                               {"dropped_small", m.dropped_small},
                               {"class_vertices_and_samples", m.class_samples},
                               {"confident_samples", m.confident_samples}};
            drawn.push_back(
                {&q.grounding, set.colors[static_cast<size_t>(q.match.class_index)], number});
            int rank = 1;
            for (const auto& c : q.grounding.candidates) {
                cands.push_back(CandidateJson(c, m.kept[static_cast<size_t>(c.component - 1)],
                                              number++, rank++));
            }
        }
        j["candidates"] = cands;
        qs.push_back(j);
    }
    doc["queries"] = qs;
    io::WriteJson(out.Path("goals.json"), doc);
    WriteOccupancy(out, grid);
    const ground::RgbImage img = ground::RenderGoalsTop(grid, rep.start, drawn);
    render::WriteRgbPng(out.Path("goals_top.png"), {img.width, img.height, img.rgb});
    rep.write_s = watch.Lap();
    rep.total_s = total.Seconds();

    nlohmann::json run = io::RunRecordHeader(cfg.command_line, false);
    run["inputs"] = {{"map", io::DescribeInput(cfg.map)}};
    if (!cfg.goals_file.empty()) run["inputs"]["goals"] = io::DescribeInput(cfg.goals_file);
    if (fs::is_regular_file(cfg.classes)) run["inputs"]["classes"] = io::DescribeInput(cfg.classes);
    if (rep.start_source.rfind("first camera of ", 0) == 0)
        run["inputs"]["trajectory"] = io::DescribeInput(rep.start_source.substr(16));
    run["streams_read"] = {"geometry", "labels"};
    run["models"] = {{"text_encoder", encoder->Describe()}};
    run["parameters"] = cfg.ToJson();
    run["summary"] = {{"vertices", rep.vertices},      {"samples", grounder->samples().Size()},
                      {"queries", rep.queries.size()}, {"candidates", rep.candidates},
                      {"reachable", rep.reachable},    {"floor_z", grid.floor_z}};
    const ground::GroundTimings& t = rep.timings;
    run["time_s"] = {
        {"read", rep.read_s},           {"text", rep.text_s},   {"samples", t.samples_s},
        {"floor", t.floor_s},           {"grid", t.grid_s},     {"start_paths", t.paths_s},
        {"classes_goals", t.classes_s}, {"write", rep.write_s}, {"total", rep.total_s}};
    run["outputs"] = {"goals.json", "map.pgm", "map.yaml", "goals_top.png", "run.json"};
    io::WriteJson(out.Path("run.json"), run);
    out.Commit();
    rep.out_dir = cfg.out_dir;
    return rep;
}

}  // namespace utto::pipelines

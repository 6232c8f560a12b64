#include "utto/view/view_scene.hpp"

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "utto/core/error.hpp"
#include "utto/core/knn.hpp"
#include "utto/eval/label_set.hpp"
#include "utto/io/npy.hpp"
#include "utto/io/ply.hpp"
#include "utto/io/provenance.hpp"
#include "utto/pipelines/segment.hpp"
#include "utto/view/trajectory.hpp"

namespace utto::view {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

/// The path of run.json's inputs.<key>, or empty.
std::string InputPath(const json& run, const std::string& key) {
    if (!run.is_object() || !run.contains("inputs") || !run["inputs"].is_object()) return {};
    const json& in = run["inputs"];
    if (!in.contains(key)) return {};
    if (in[key].is_string()) return in[key].get<std::string>();
    if (in[key].is_object() && in[key].contains("path") && in[key]["path"].is_string())
        return in[key]["path"].get<std::string>();
    return {};
}

json ReadIfPresent(const fs::path& p) {
    return fs::is_regular_file(p) ? io::ReadJson(p.string()) : json();
}

/// The label set named by a segment run.json: a built-in set, the class file, or the inline names.
eval::LabelSet RunLabelSet(const json& run, const std::string& run_json) {
    const std::string name = run.value("labelset", std::string());
    if (name.empty() || !run.contains("classes") || !run["classes"].is_array())
        throw core::FileError(run_json, "labelset/classes",
                              "missing; expected the run record of utto segment or refine");
    const auto names = run["classes"].get<std::vector<std::string>>();
    if (eval::IsBuiltinLabelSet(name)) return eval::BuiltinLabelSet(name);
    if (fs::is_regular_file(name)) return pipelines::ResolveSegmentClasses(name);
    std::string joined;
    for (const auto& n : names) joined += n + ",";
    eval::LabelSet set = pipelines::ResolveSegmentClasses(joined);
    if (run.contains("class_ids") && run["class_ids"].is_array()) {
        const auto ids = run["class_ids"].get<std::vector<int>>();
        if (ids.size() == set.ids.size()) set.ids = ids;
        set.max_id = ids.empty() ? 0 : *std::max_element(ids.begin(), ids.end());
    }
    return set;
}

/// Per-vertex ids mapped to class indices (-1 outside the label set).
std::vector<int16_t> ToClassIndex(const std::vector<double>& ids, const std::vector<int>& table) {
    std::vector<int16_t> out(ids.size(), -1);
    for (size_t v = 0; v < ids.size(); ++v) {
        const auto id = static_cast<int64_t>(ids[v]);
        if (id >= 0 && id < static_cast<int64_t>(table.size()))
            out[v] = static_cast<int16_t>(table[static_cast<size_t>(id)]);
    }
    return out;
}

/// Ground-truth class per vertex: the reference's own vertex when it is the same mesh, else its
/// nearest reference vertex.
std::vector<int16_t> GroundTruthFor(const core::Points3f& positions, const core::Scene& gt,
                                    const std::string& gt_path, const std::vector<int>& table) {
    const auto it = gt.scalars.find("label");
    if (it == gt.scalars.end())
        throw core::FileError(gt_path, "label", "missing; expected a per-vertex label property");
    std::vector<int16_t> gt_class = ToClassIndex(it->second, table);
    bool same = gt.NumVertices() == positions.rows();
    for (Eigen::Index v = 0; same && v < positions.rows();
         v += std::max<Eigen::Index>(1, positions.rows() / 64))
        same = (gt.positions.row(v) - positions.row(v)).cwiseAbs().maxCoeff() < 1e-5f;
    if (same) return gt_class;
    const core::KdTree tree(gt.positions.data(), gt.NumVertices(), 3);
    std::vector<int16_t> out(static_cast<size_t>(positions.rows()), -1);
    for (Eigen::Index v = 0; v < positions.rows(); ++v) {
        int32_t index = -1;
        float d2 = 0;
        if (tree.Knn(positions.row(v).data(), 1, &index, &d2) == 1)
            out[static_cast<size_t>(v)] = gt_class[static_cast<size_t>(index)];
    }
    return out;
}

void ReadTopThree(const std::string& path, int64_t n, int classes, ViewScene& s) {
    const core::MatrixXfR p = io::ReadNpyMatrix(path, "probs");
    if (p.rows() != n || p.cols() != classes) {
        s.notes.push_back(path + ": shape " + std::to_string(p.rows()) + "x" +
                          std::to_string(p.cols()) + " does not match " + std::to_string(n) +
                          " vertices x " + std::to_string(classes) + " classes; top-3 left out");
        return;
    }
    s.top_class.assign(static_cast<size_t>(n) * 3, -1);
    s.top_prob.assign(static_cast<size_t>(n) * 3, 0.0f);
    for (int64_t v = 0; v < n; ++v) {
        int best[3] = {-1, -1, -1};
        for (int c = 0; c < classes; ++c) {
            const float x = p(v, c);
            for (int k = 0; k < 3; ++k) {
                if (best[k] < 0 || x > p(v, best[k])) {
                    for (int j = 2; j > k; --j) best[j] = best[j - 1];
                    best[k] = c;
                    break;
                }
            }
        }
        for (int k = 0; k < 3; ++k) {
            s.top_class[static_cast<size_t>(v) * 3 + static_cast<size_t>(k)] =
                static_cast<int16_t>(best[k]);
            s.top_prob[static_cast<size_t>(v) * 3 + static_cast<size_t>(k)] =
                best[k] < 0 ? 0.0f : p(v, best[k]);
        }
    }
}

void ReadBackbone(const std::string& path, int64_t n, int classes, ViewScene& s) {
    const core::MatrixXfR u = io::ReadNpyMatrix(path, "unary");
    if (u.rows() != n || u.cols() != classes) {
        s.notes.push_back(path +
                          ": shape does not match the labels; backbone-only labels left out");
        return;
    }
    s.backbone.resize(static_cast<size_t>(n));
    for (int64_t v = 0; v < n; ++v) {
        Eigen::Index best = 0;
        u.row(v).maxCoeff(&best);
        s.backbone[static_cast<size_t>(v)] = static_cast<int16_t>(best);
    }
}

void LoadSegment(const fs::path& dir, const LoadOptions& options, ViewScene& s,
                 std::string* scene_input) {
    const fs::path run_json = dir / "run.json";
    if (!fs::is_regular_file(run_json))
        throw core::FileError(run_json.string(), "file", "missing beside labels.ply");
    const json run = io::ReadJson(run_json.string());
    const eval::LabelSet set = RunLabelSet(run, run_json.string());
    s.label_set = set.name;
    for (int c = 0; c < set.NumClasses(); ++c) {
        const auto i = static_cast<size_t>(c);
        s.classes.push_back({set.names[i], set.ids[i], set.colors[i]});
    }
    const std::string labels_path = (dir / "labels.ply").string();
    core::Scene labelled = io::ReadPly(labels_path);
    const auto label = labelled.scalars.find("label");
    if (label == labelled.scalars.end())
        throw core::FileError(labels_path, "label", "missing; expected per-vertex labels");
    const std::vector<int> table = set.IndexTable();
    s.positions = std::move(labelled.positions);
    s.faces = std::move(labelled.faces);
    s.label = ToClassIndex(label->second, table);
    for (const char* field : {"confidence", "uncertainty"}) {
        const auto it = labelled.scalars.find(field);
        if (it == labelled.scalars.end()) continue;
        auto& dst = std::string(field) == "confidence" ? s.confidence : s.uncertainty;
        dst.assign(it->second.begin(), it->second.end());
    }
    s.sources.push_back(labels_path);
    const int64_t n = s.NumVertices();
    if (fs::is_regular_file(dir / "probs.npy"))
        ReadTopThree((dir / "probs.npy").string(), n, set.NumClasses(), s);
    if (fs::is_regular_file(dir / "unary.npy"))
        ReadBackbone((dir / "unary.npy").string(), n, set.NumClasses(), s);

    *scene_input = InputPath(run, "scene");
    std::string gt = options.ground_truth;
    if (gt.empty()) gt = InputPath(ReadIfPresent(dir / "metrics.json"), "gt");
    core::Scene reference;
    if (gt.empty() && !scene_input->empty() && fs::is_regular_file(*scene_input)) {
        reference = io::ReadPly(*scene_input);
        if (reference.scalars.count("label") > 0) gt = *scene_input;
    } else if (!gt.empty() && fs::is_regular_file(gt)) {
        reference = io::ReadPly(gt);
    }
    if (gt.empty()) {
        s.notes.push_back(
            "no reference labels (no metrics.json, no --gt, the input scene has no label)");
    } else if (!fs::is_regular_file(gt)) {
        if (!options.ground_truth.empty()) throw core::FileError(gt, "file", "not found (--gt)");
        s.notes.push_back("reference " + gt + " not found; ground truth left out");
    } else if (reference.scalars.count("label") == 0 && options.ground_truth.empty()) {
        s.notes.push_back("reference " + gt + " has no per-vertex label; ground truth left out");
    } else {
        s.ground_truth = GroundTruthFor(s.positions, reference, gt, table);
        s.sources.push_back(gt);
    }
}

}  // namespace

std::vector<int> ClassesPresent(const std::vector<int16_t>& field, int num_classes) {
    std::vector<char> seen(static_cast<size_t>(std::max(num_classes, 0)), 0);
    for (const int16_t c : field) {
        if (c >= 0 && c < num_classes) seen[static_cast<size_t>(c)] = 1;
    }
    std::vector<int> out;
    for (int c = 0; c < num_classes; ++c) {
        if (seen[static_cast<size_t>(c)] != 0) out.push_back(c);
    }
    return out;
}

ViewScene LoadViewScene(const std::vector<std::string>& run_dirs, const LoadOptions& options) {
    if (run_dirs.empty()) throw core::ConfigError("RUN_DIR: give at least one run folder");
    ViewScene s;
    std::string segment_dir, recon_dir, map_path, scene_input;
    for (const auto& d : run_dirs) {
        const fs::path dir(d);
        if (!fs::is_directory(dir)) throw core::ConfigError("RUN_DIR = " + d + ": not a folder");
        bool known = false;
        if (fs::is_regular_file(dir / "labels.ply")) {
            if (!segment_dir.empty())
                throw core::ConfigError(std::string("RUN_DIR = ")
                                            .append(d)
                                            .append(": a second segmentation (first: ")
                                            .append(segment_dir)
                                            .append(")"));
            segment_dir = d;
            known = true;
        }
        if (fs::is_regular_file(dir / "trajectory.txt")) {
            recon_dir = d;
            known = true;
        }
        if (fs::is_regular_file(dir / "goals.json")) {
            const auto goals = ReadGoals((dir / "goals.json").string());
            s.goals.insert(s.goals.end(), goals.begin(), goals.end());
            s.sources.push_back((dir / "goals.json").string());
            if (map_path.empty()) map_path = InputPath(ReadIfPresent(dir / "run.json"), "map");
            known = true;
        }
        if (!known)
            throw core::ConfigError("RUN_DIR = " + d +
                                    ": holds none of labels.ply, trajectory.txt, goals.json");
    }
    if (!segment_dir.empty()) LoadSegment(segment_dir, options, s, &scene_input);
    if (recon_dir.empty() && !scene_input.empty() &&
        fs::is_regular_file(fs::path(scene_input).parent_path() / "trajectory.txt"))
        recon_dir = fs::path(scene_input).parent_path().string();
    if (!recon_dir.empty()) {
        const fs::path traj = fs::path(recon_dir) / "trajectory.txt";
        s.trajectory = ReadTumPositions(traj.string());
        s.sources.push_back(traj.string());
        if (s.NumVertices() == 0 && fs::is_regular_file(fs::path(recon_dir) / "mesh.ply"))
            map_path = (fs::path(recon_dir) / "mesh.ply").string();
    }
    if (s.NumVertices() == 0) {
        if (map_path.empty())
            throw core::ConfigError(
                "RUN_DIR: no geometry (labels.ply, a reconstruction's mesh.ply or the goals' map)");
        core::Scene geometry = io::ReadPly(map_path);
        s.positions = std::move(geometry.positions);
        s.faces = std::move(geometry.faces);
        s.sources.push_back(map_path);
    }
    if (s.NumVertices() == 0) throw core::FileError(s.sources.back(), "vertex", "no vertices");
    s.title = fs::path(segment_dir.empty() ? run_dirs.front() : segment_dir).filename().string();
    if (s.title.empty()) s.title = run_dirs.front();
    return s;
}

ViewScene SubsetVertices(const ViewScene& s, const std::vector<int32_t>& kept,
                         const core::Faces3i& faces) {
    ViewScene o;
    o.title = s.title;
    o.sources = s.sources;
    o.classes = s.classes;
    o.label_set = s.label_set;
    o.goals = s.goals;
    o.trajectory = s.trajectory;
    o.notes = s.notes;
    o.faces = faces;
    o.positions.resize(static_cast<Eigen::Index>(kept.size()), 3);
    for (size_t i = 0; i < kept.size(); ++i)
        o.positions.row(static_cast<Eigen::Index>(i)) = s.positions.row(kept[i]);
    auto pick = [&](const auto& src, auto& dst, size_t width) {
        if (src.empty()) return;
        dst.resize(kept.size() * width);
        for (size_t i = 0; i < kept.size(); ++i) {
            for (size_t k = 0; k < width; ++k)
                dst[i * width + k] = src[static_cast<size_t>(kept[i]) * width + k];
        }
    };
    pick(s.label, o.label, 1);
    pick(s.ground_truth, o.ground_truth, 1);
    pick(s.backbone, o.backbone, 1);
    pick(s.confidence, o.confidence, 1);
    pick(s.uncertainty, o.uncertainty, 1);
    pick(s.top_class, o.top_class, 3);
    pick(s.top_prob, o.top_prob, 3);
    return o;
}

}  // namespace utto::view

#pragma once
// Small hand-made run folders for the view tests: a segmented height field (three ScanNet20
// classes in bands along x, uncertainty rising along y), its reference mesh, and goals.json.

#include <cmath>
#include <string>
#include <vector>

#include "../common/temp_dir.hpp"
#include "utto/eval/label_set.hpp"
#include "utto/io/atomic_file.hpp"
#include "utto/io/npy.hpp"
#include "utto/io/ply.hpp"
#include "utto/io/provenance.hpp"

namespace utto::testing {

struct SegmentedFixture {
    std::string run_dir, gt_path;
    std::vector<std::string> present, absent;  ///< class names predicted somewhere / nowhere
    int64_t vertices = 0;
};

/// A (side x side)-vertex height field over [0, 4] x [0, 3] m. Predicted class index by x band
/// (classes 1, 4, 6 of ScanNet20: floor, chair, table), ground truth the same except the last
/// tenth of x (class 1), backbone-only labels the band's class except where y < 1 (class 4),
/// probabilities with a known order, uncertainty = y / 3.
inline SegmentedFixture MakeSegmentedRun(const TempDir& dir, int side = 40) {
    const eval::LabelSet set = eval::BuiltinLabelSet("scannet20");
    const int C = set.NumClasses();
    const int bands[3] = {1, 4, 6};
    core::Scene mesh, gt;
    const int n = side * side;
    mesh.positions.resize(n, 3);
    for (int i = 0; i < side; ++i) {
        for (int j = 0; j < side; ++j) {
            const float x = 4.0f * static_cast<float>(i) / static_cast<float>(side - 1);
            const float y = 3.0f * static_cast<float>(j) / static_cast<float>(side - 1);
            mesh.positions.row(i * side + j) << x, y,
                0.25f * std::sin(x * 2.0f) * std::cos(y * 1.5f);
        }
    }
    mesh.faces.resize(2 * (side - 1) * (side - 1), 3);
    int f = 0;
    for (int i = 0; i + 1 < side; ++i) {
        for (int j = 0; j + 1 < side; ++j) {
            const int a = i * side + j, b = a + side;
            mesh.faces.row(f++) << a, b, a + 1;
            mesh.faces.row(f++) << a + 1, b, b + 1;
        }
    }
    auto& label = mesh.scalars["label"];
    auto& confidence = mesh.scalars["confidence"];
    auto& uncertainty = mesh.scalars["uncertainty"];
    gt.positions = mesh.positions;
    gt.faces = mesh.faces;
    auto& gt_label = gt.scalars["label"];
    core::MatrixXfR probs = core::MatrixXfR::Constant(n, C, 0.01f),
                    unary = core::MatrixXfR::Constant(n, C, 0.01f);
    for (int v = 0; v < n; ++v) {
        const float x = mesh.positions(v, 0), y = mesh.positions(v, 1);
        const int band = std::min(2, static_cast<int>(x / (4.0f / 3.0f)));
        const int c = bands[band];
        label.push_back(set.ids[static_cast<size_t>(c)]);
        gt_label.push_back(set.ids[static_cast<size_t>(x > 3.6f ? 1 : c)]);
        uncertainty.push_back(y / 3.0f);
        confidence.push_back(1.0f - y / 3.0f);
        probs(v, c) = 0.6f;
        probs(v, (c + 2) % C) = 0.25f;
        probs(v, (c + 5) % C) = 0.1f;
        unary(v, y < 1.0f ? 4 : c) = 0.9f;
    }
    SegmentedFixture fx;
    fx.vertices = n;
    fx.run_dir = dir.File("segment");
    fx.gt_path = dir.File("scene_gt.ply");
    std::filesystem::create_directories(fx.run_dir);
    io::WritePly(fx.run_dir + "/labels.ply", mesh);
    io::WritePly(fx.gt_path, gt);
    io::WriteNpy(fx.run_dir + "/probs.npy", probs);
    io::WriteNpy(fx.run_dir + "/unary.npy", unary);
    nlohmann::json run = {{"labelset", "scannet20"},
                          {"classes", set.names},
                          {"class_ids", set.ids},
                          {"inputs", {{"scene", {{"path", fx.gt_path}}}}}};
    io::WriteJson(fx.run_dir + "/run.json", run);
    for (int c = 0; c < C; ++c) {
        const bool used = c == 1 || c == 4 || c == 6;
        (used ? fx.present : fx.absent).push_back(set.names[static_cast<size_t>(c)]);
    }
    return fx;
}

/// goals.json with "couch" -> sofa (two candidates, the second unreachable) and a query without
/// a match; run.json names `map` as the grounded map.
inline std::string MakeGroundRun(const TempDir& dir, const std::string& map) {
    const std::string out = dir.File("ground");
    std::filesystem::create_directories(out);
    const std::string goals = R"({
  "frame": "gravity", "cell": 0.05, "start": {"x": 0.2, "y": 0.2},
  "queries": [
    {"query": "couch", "class": {"name": "sofa", "id": 6, "cosine": 0.83},
     "candidates": [
       {"rank": 1, "component": 0, "area": 1.2, "centroid": [3.0, 1.5, 0.4],
        "bbox": {"min": [2.5, 1.0, 0.0], "max": [3.5, 2.0, 0.8]},
        "goal": {"x": 2.0, "y": 1.5, "z": 0.3, "yaw": 0.0}, "reachable": true, "path_length": 2.3},
       {"rank": 2, "component": 1, "area": 0.3, "centroid": [1.0, 2.5, 0.4],
        "bbox": {"min": [0.8, 2.3, 0.0], "max": [1.2, 2.7, 0.8]},
        "goal": {"x": 1.0, "y": 1.0, "z": 0.3, "yaw": 1.5708}, "reachable": false, "path_length": null,
        "reason": "no free cell in the standoff ring"}
     ]},
    {"query": "a purple unicorn", "class": null, "no_match": "best cosine 0.21 < --min-similarity 0.5",
     "candidates": []}
  ]
})";
    io::WriteTextAtomic(out + "/goals.json", goals);
    io::WriteJson(out + "/run.json",
                  {{"inputs", {{"map", {{"path", map}, {"bytes", 0}, {"crc32", "0"}}}}}});
    return out;
}

}  // namespace utto::testing

#include "utto/eval/io/ground_truth.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "utto/core/error.hpp"
#include "utto/eval/io/mappings.hpp"
#include "utto/io/ply.hpp"
#include "utto/io/provenance.hpp"

namespace utto::eval::io {
namespace fs = std::filesystem;
namespace {

/// "scene0000_00" from ".../scene0000_00_vh_clean_2.ply".
std::string ScanNetSceneId(const std::string& mesh_path) {
    const std::string stem = fs::path(mesh_path).filename().string();
    const auto pos = stem.find("_vh_clean");
    if (pos == std::string::npos) {
        throw core::FileError(mesh_path, "file name",
                              "expected <scene>_vh_clean_2.ply to find the annotation beside it");
    }
    return stem.substr(0, pos);
}

}  // namespace

LabelledVertices ReadScanNetLabels(const std::string& labels_ply, const std::string& mesh_path) {
    LabelledVertices gt = ReadLabelPly(labels_ply, "label");
    if (!mesh_path.empty()) {
        const core::Scene mesh = utto::io::ReadPly(mesh_path);
        if (mesh.NumVertices() != static_cast<int64_t>(gt.labels.size())) {
            throw core::FileError(labels_ply, "element vertex",
                                  std::to_string(gt.labels.size()) +
                                      " labelled vertices but the mesh " + mesh_path + " has " +
                                      std::to_string(mesh.NumVertices()));
        }
    }
    return gt;
}

LabelledVertices ReadScanNetAggregation(const std::string& mesh_path, const std::string& tsv_path,
                                        const std::string& column) {
    const std::string scene = ScanNetSceneId(mesh_path);
    const fs::path dir = fs::path(mesh_path).parent_path();
    const std::string segs_path = (dir / (scene + "_vh_clean_2.0.010000.segs.json")).string();
    std::string agg_path = (dir / (scene + ".aggregation.json")).string();
    if (!fs::exists(agg_path)) agg_path = (dir / (scene + "_vh_clean.aggregation.json")).string();
    if (!fs::exists(agg_path)) {
        throw core::FileError(
            (dir / (scene + ".aggregation.json")).string(), "open",
            "the scene's aggregation file is missing (also tried _vh_clean.aggregation.json)");
    }
    const auto map = ReadScanNetLabelMap(tsv_path, column);
    core::Scene mesh = utto::io::ReadPly(mesh_path);
    const nlohmann::json segs = utto::io::ReadJson(segs_path);
    const nlohmann::json agg = utto::io::ReadJson(agg_path);
    if (!segs.contains("segIndices") || !segs["segIndices"].is_array()) {
        throw core::FileError(segs_path, "segIndices", "missing or not an array");
    }
    const auto& seg_indices = segs["segIndices"];
    if (static_cast<int64_t>(seg_indices.size()) != mesh.NumVertices()) {
        throw core::FileError(segs_path, "segIndices",
                              std::to_string(seg_indices.size()) + " entries for " +
                                  std::to_string(mesh.NumVertices()) + " vertices of " + mesh_path);
    }
    if (!agg.contains("segGroups") || !agg["segGroups"].is_array()) {
        throw core::FileError(agg_path, "segGroups", "missing or not an array");
    }
    // segment id -> label of the last group that lists it
    std::unordered_map<int64_t, int> seg_label;
    size_t g = 0;
    for (const auto& group : agg["segGroups"]) {
        const std::string where = "segGroups[" + std::to_string(g++) + "]";
        if (!group.contains("label") || !group["label"].is_string() ||
            !group.contains("segments")) {
            throw core::FileError(agg_path, where, "needs a string 'label' and a 'segments' array");
        }
        const auto it = map.find(group["label"].get<std::string>());
        const int id = it == map.end() ? 0 : it->second;
        if (!group["segments"].is_array())
            throw core::FileError(agg_path, where + ".segments",
                                  "expected an array of segment ids");
        for (const auto& s : group["segments"]) {
            if (!s.is_number_integer())
                throw core::FileError(agg_path, where + ".segments",
                                      "expected integer segment ids");
            seg_label[s.get<int64_t>()] = id;
        }
    }
    LabelledVertices out;
    out.source = mesh_path;
    out.labels.resize(seg_indices.size(), 0);
    for (size_t v = 0; v < seg_indices.size(); ++v) {
        if (!seg_indices[v].is_number_integer())
            throw core::FileError(segs_path, "segIndices[" + std::to_string(v) + "]",
                                  "expected an integer segment id");
        const auto it = seg_label.find(seg_indices[v].get<int64_t>());
        if (it != seg_label.end()) out.labels[v] = it->second;
    }
    out.positions = std::move(mesh.positions);
    return out;
}

LabelledVertices ReadMatterportMesh(const std::string& ply_path, const std::string& category_tsv,
                                    const MatterportVoteOptions& options) {
    const std::vector<int> category_to_nyu = ReadMatterportCategoryMap(category_tsv);
    core::Scene mesh = utto::io::ReadPly(ply_path);
    if (mesh.NumVertices() == 0)
        throw core::FileError(ply_path, "element vertex", "the mesh has no vertices");
    const auto it = mesh.face_scalars.find("category_id");
    if (!mesh.HasFaces() || it == mesh.face_scalars.end()) {
        throw core::FileError(ply_path, "face property category_id",
                              "missing (expected a Matterport segmentation mesh)");
    }
    const std::vector<double>& category = it->second;
    // Rank of each nyu40 id in the tie-break order; ids outside the evaluated list become 0.
    const int max_nyu =
        std::max(40, *std::max_element(category_to_nyu.begin(), category_to_nyu.end()));
    if (max_nyu > 0xFFFF) {  // ranks are packed into the low 16 bits of the vote keys below
        throw core::FileError(
            category_tsv, "nyu40id",
            "id " + std::to_string(max_nyu) + " is above 65535 (expected NYU40 ids)");
    }
    std::vector<int> rank(static_cast<size_t>(max_nyu) + 1, -1);
    if (options.evaluated_ids.empty()) {
        for (int id = 0; id <= max_nyu; ++id) rank[static_cast<size_t>(id)] = id;
    } else {
        rank[0] = 0;
        for (size_t i = 0; i < options.evaluated_ids.size(); ++i) {
            const int id = options.evaluated_ids[i];
            if (id >= 0 && id <= max_nyu) rank[static_cast<size_t>(id)] = static_cast<int>(i) + 1;
        }
    }
    std::vector<int> by_rank(rank.size(), 0);
    for (size_t id = 0; id < rank.size(); ++id) {
        if (rank[id] >= 0) by_rank[static_cast<size_t>(rank[id])] = static_cast<int>(id);
    }
    // (vertex, rank) pairs sorted, then a run-length majority per vertex (ties: smallest rank).
    std::vector<uint64_t> keys;
    keys.reserve(static_cast<size_t>(mesh.faces.size()));
    for (int64_t f = 0; f < mesh.faces.rows(); ++f) {
        const double c = category[static_cast<size_t>(f)];
        if (std::floor(c) != c || c < -1 || c >= static_cast<double>(category_to_nyu.size())) {
            throw core::FileError(ply_path, "face " + std::to_string(f) + " category_id",
                                  "expected -1..." + std::to_string(category_to_nyu.size() - 1) +
                                      " (rows of " + category_tsv + "), got " + std::to_string(c));
        }
        const int k = std::max(0, static_cast<int>(c));
        const int nyu = category_to_nyu[static_cast<size_t>(k)];
        const int r = rank[static_cast<size_t>(nyu)] >= 0 ? rank[static_cast<size_t>(nyu)] : 0;
        for (int j = 0; j < 3; ++j) {
            keys.push_back((static_cast<uint64_t>(mesh.faces(f, j)) << 16) |
                           static_cast<uint64_t>(r));
        }
    }
    std::sort(keys.begin(), keys.end());
    LabelledVertices out;
    out.source = ply_path;
    out.labels.assign(static_cast<size_t>(mesh.NumVertices()), 0);
    size_t i = 0;
    while (i < keys.size()) {
        const uint64_t v = keys[i] >> 16;
        int best_rank = 0;
        size_t best_count = 0;
        while (i < keys.size() && (keys[i] >> 16) == v) {
            size_t j = i;
            while (j < keys.size() && keys[j] == keys[i]) ++j;
            if (j - i > best_count) {
                best_count = j - i;
                best_rank = static_cast<int>(keys[i] & 0xFFFF);
            }
            i = j;
        }
        out.labels[v] = by_rank[static_cast<size_t>(best_rank)];
    }
    out.positions = std::move(mesh.positions);
    return out;
}

LabelledVertices ReadSynthRoomsGroundTruth(const std::string& gt_ply) {
    return ReadLabelPly(gt_ply, "label");
}

}  // namespace utto::eval::io

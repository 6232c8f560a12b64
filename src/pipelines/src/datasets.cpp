#include "utto/pipelines/datasets.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "utto/core/error.hpp"

namespace utto::pipelines {
namespace fs = std::filesystem;
namespace {

std::vector<std::string> ReadSplitList(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw core::FileError(path, "open", "cannot open the split list");
    std::vector<std::string> ids;
    std::string line;
    while (std::getline(in, line)) {
        while (!line.empty() && (line.back() == '\r' || line.back() == ' ' || line.back() == '\t'))
            line.pop_back();
        const auto b = line.find_first_not_of(" \t");
        if (b == std::string::npos || line[b] == '#') continue;
        ids.push_back(line.substr(b));
    }
    if (ids.empty()) throw core::FileError(path, "scenes", "the split list is empty");
    return ids;
}

std::string FirstExisting(const std::vector<fs::path>& candidates) {
    for (const auto& c : candidates) {
        if (fs::is_regular_file(c)) return c.string();
    }
    return "";
}

std::string SplitList(const DatasetOptions& o, const std::vector<fs::path>& candidates) {
    if (!o.split_file.empty()) return o.split_file;
    const std::string found = FirstExisting(candidates);
    if (found.empty()) {
        throw core::FileError(candidates.front().string(), "split",
                              "no split list for '" + o.split + "' (also tried " +
                                  candidates.back().string() + "); pass --split-file");
    }
    return found;
}

void RequireFile(const std::string& path, const std::string& what) {
    if (!fs::is_regular_file(path)) throw core::FileError(path, what, "missing");
}

std::vector<DatasetScene> ScanNetScenes(const DatasetOptions& o) {
    const fs::path root(o.root);
    const auto ids = ReadSplitList(
        SplitList(o, {root / ("scannetv2_" + o.split + ".txt"), root / (o.split + ".txt")}));
    const fs::path scans = fs::is_directory(root / "scans") ? root / "scans" : root;
    std::vector<DatasetScene> scenes;
    for (const auto& id : ids) {
        const fs::path dir = scans / id;
        DatasetScene s;
        s.id = id;
        s.reference = (dir / (id + "_vh_clean_2.ply")).string();
        RequireFile(s.reference, "mesh");
        RequireFile((dir / (id + "_vh_clean_2.labels.ply")).string(), "ground truth");
        if (fs::is_regular_file(dir / (id + ".sens"))) s.depth = (dir / (id + ".sens")).string();
        scenes.push_back(std::move(s));
    }
    return scenes;
}

int RegionNumber(const fs::path& p) {
    const std::string stem = p.stem().string();
    try {
        return std::stoi(stem.substr(6));
    } catch (const std::exception&) {
        return -1;
    }
}

std::vector<DatasetScene> MatterportScenes(const DatasetOptions& o) {
    const fs::path root(o.root);
    const auto houses = ReadSplitList(
        SplitList(o, {root / ("scenes_" + o.split + ".txt"), root / (o.split + ".txt")}));
    std::vector<DatasetScene> scenes;
    for (const auto& house : houses) {
        const fs::path seg = root / house / "region_segmentations";
        if (!fs::is_directory(seg))
            throw core::FileError(seg.string(), "region_segmentations", "missing folder");
        std::vector<fs::path> regions;
        for (const auto& e : fs::recursive_directory_iterator(seg)) {
            const auto name = e.path().filename().string();
            if (e.is_regular_file() && name.rfind("region", 0) == 0 &&
                e.path().extension() == ".ply") {
                regions.push_back(e.path());
            }
        }
        if (regions.empty())
            throw core::FileError(seg.string(), "regions", "no region*.ply inside");
        std::sort(regions.begin(), regions.end(), [](const fs::path& a, const fs::path& b) {
            return RegionNumber(a) != RegionNumber(b) ? RegionNumber(a) < RegionNumber(b) : a < b;
        });
        for (const auto& r : regions)
            scenes.push_back({house + "_" + r.stem().string(), r.string(), ""});
    }
    return scenes;
}

std::vector<DatasetScene> SynthRoomsScenes(const DatasetOptions& o) {
    const fs::path root(o.root);
    std::vector<std::string> ids;
    fs::path base = root;
    const std::string list =
        o.split_file.empty() ? FirstExisting({root / (o.split + ".txt")}) : o.split_file;
    if (!list.empty()) {
        ids = ReadSplitList(list);
    } else {
        if (fs::is_directory(root / o.split)) base = root / o.split;
        if (!fs::is_directory(base)) throw core::FileError(base.string(), "root", "not a folder");
        for (const auto& e : fs::directory_iterator(base)) {
            const std::string id = e.path().filename().string();
            if (e.is_directory() && fs::is_regular_file(e.path() / (id + "_gt.ply")))
                ids.push_back(id);
        }
        std::sort(ids.begin(), ids.end());
        if (ids.empty())
            throw core::FileError(base.string(), "scenes", "no SCENE/SCENE_gt.ply folders inside");
    }
    std::vector<DatasetScene> scenes;
    for (const auto& id : ids) {
        const fs::path dir = base / id;
        DatasetScene s{id, (dir / (id + "_gt.ply")).string(), dir.string()};
        RequireFile(s.reference, "ground truth");
        scenes.push_back(std::move(s));
    }
    return scenes;
}

}  // namespace

void DatasetOptions::Validate() const {
    if (dataset != "synthrooms" && dataset != "scannet" && dataset != "matterport") {
        throw core::ConfigError("--dataset = '" + dataset +
                                "': expected synthrooms, scannet or matterport");
    }
    if (root.empty()) throw core::ConfigError("--root = '': expected the dataset folder");
    if (!fs::is_directory(root)) throw core::FileError(root, "--root", "not a folder");
    if (split.empty() && split_file.empty())
        throw core::ConfigError("--split = '': expected a split name such as val");
}

std::vector<DatasetScene> ListScenes(const DatasetOptions& o) {
    o.Validate();
    if (o.dataset == "scannet") return ScanNetScenes(o);
    if (o.dataset == "matterport") return MatterportScenes(o);
    return SynthRoomsScenes(o);
}

std::vector<std::string> DefaultLabelSets(const std::string& dataset) {
    if (dataset == "scannet") return {"scannet20", "scannet40", "scannet200"};
    if (dataset == "matterport") return {"matterport21"};
    return {"scannet20", "scannet40"};
}

std::pair<std::string, EvalOptions> GroundTruthSource(const DatasetOptions& o,
                                                      const DatasetScene& scene,
                                                      const eval::LabelSet& set, EvalOptions base) {
    base.mapping = o.mapping;
    if (o.dataset == "scannet") {
        if (set.space == eval::IdSpace::kScanNet200) {
            if (o.mapping.empty()) {
                throw core::ConfigError(
                    "--mapping = '': label set " + set.name +
                    " on ScanNet needs --mapping scannetv2-labels.combined.tsv");
            }
            base.gt_format = "scannet-aggregation";
            return {scene.reference, base};
        }
        base.gt_format = "labels";
        const std::string ref = scene.reference;
        return {ref.substr(0, ref.size() - 4) + ".labels.ply", base};
    }
    if (o.dataset == "matterport") {
        if (o.mapping.empty()) {
            throw core::ConfigError(
                "--mapping = '': Matterport needs --mapping category_mapping.tsv");
        }
        base.gt_format = "matterport";
        return {scene.reference, base};
    }
    base.gt_format = "labels";
    return {scene.reference, base};
}

std::vector<size_t> ShardScenes(size_t num_scenes, int index, int count) {
    if (count < 1 || index < 0 || index >= count) {
        throw core::ConfigError("--shard = " + std::to_string(index) + "/" + std::to_string(count) +
                                ": expected i/n with 0 <= i < n");
    }
    std::vector<size_t> out;
    for (size_t k = static_cast<size_t>(index); k < num_scenes; k += static_cast<size_t>(count))
        out.push_back(k);
    return out;
}

}  // namespace utto::pipelines

#include "utto/pipelines/split_results.hpp"

#include <algorithm>
#include <filesystem>

#include "utto/core/error.hpp"
#include "utto/eval/label_set.hpp"
#include "utto/io/provenance.hpp"
#include "utto/pipelines/evaluate.hpp"

namespace utto::pipelines {
namespace fs = std::filesystem;

std::string LabelSetDirName(const std::string& label_set_arg) {
    if (eval::IsBuiltinLabelSet(label_set_arg)) return label_set_arg;
    return fs::path(label_set_arg).stem().string();
}

namespace {
std::vector<fs::path> SortedSubdirs(const fs::path& dir) {
    std::vector<fs::path> out;
    for (const auto& e : fs::directory_iterator(dir)) {
        const std::string name = e.path().filename().string();
        if (e.is_directory() && !name.empty() && name[0] != '_' && name[0] != '.')
            out.push_back(e.path());
    }
    std::sort(out.begin(), out.end());
    return out;
}
}  // namespace

std::map<SplitKey, SplitAggregate> CollectFinished(const std::vector<std::string>& out_dirs) {
    std::map<SplitKey, SplitAggregate> into;
    std::map<std::pair<SplitKey, std::string>, std::vector<int64_t>> seen;  // scene -> its counts
    for (const auto& out_dir : out_dirs) {
        if (!fs::is_directory(out_dir))
            throw core::FileError(out_dir, "folder", "not a folder of `utto run` results");
        for (const auto& method_dir : SortedSubdirs(out_dir)) {
            for (const auto& set_dir : SortedSubdirs(method_dir)) {
                for (const auto& scene_dir : SortedSubdirs(set_dir)) {
                    if (!fs::is_regular_file(scene_dir / kDoneMarker)) continue;
                    const std::string path = (scene_dir / "metrics.json").string();
                    const nlohmann::json doc = utto::io::ReadJson(path);
                    StoredConfusion stored = ReadStoredConfusion(doc, path);
                    const std::string dataset = doc.value("dataset", "");
                    const std::string method = doc.value("method", method_dir.filename().string());
                    const std::string scene = doc.value("scene", scene_dir.filename().string());
                    const SplitKey key{dataset, method, set_dir.filename().string()};
                    const auto prev = seen.find({key, scene});
                    if (prev != seen.end()) {
                        if (prev->second == stored.confusion.counts) continue;
                        throw core::FileError(path, "scene",
                                              "scene " + scene + " of " + method + "/" +
                                                  std::get<2>(key) +
                                                  " appears twice with different results");
                    }
                    auto [it, inserted] = into.try_emplace(key);
                    SplitAggregate& agg = it->second;
                    if (inserted) {
                        agg.dataset = dataset;
                        agg.method = method;
                        agg.label_set = stored.label_set;
                        agg.confusion = eval::ConfusionMatrix::Zero(stored.label_set.NumClasses());
                    } else if (agg.label_set.ids != stored.label_set.ids) {
                        throw core::FileError(path, "label_set",
                                              "differs from other scenes of " + method + "/" +
                                                  std::get<2>(key) + " (ids do not match)");
                    }
                    seen[{key, scene}] = stored.confusion.counts;
                    agg.confusion.Add(stored.confusion);
                    agg.scenes.push_back(scene);
                }
            }
        }
    }
    for (auto& [key, agg] : into) std::sort(agg.scenes.begin(), agg.scenes.end());
    return into;
}

}  // namespace utto::pipelines

#include "utto/pipelines/run_split.hpp"

#include <charconv>
#include <filesystem>
#include <optional>
#include <set>

#include "utto/core/error.hpp"
#include "utto/eval/io/label_files.hpp"
#include "utto/io/atomic_file.hpp"
#include "utto/io/ply.hpp"
#include "utto/io/provenance.hpp"
#include "utto/pipelines/eval_ground.hpp"
#include "utto/pipelines/ground.hpp"
#include "utto/pipelines/results_index.hpp"
#include "utto/pipelines/split_results.hpp"

namespace utto::pipelines {
namespace fs = std::filesystem;
namespace {

struct LabelSetArg {
    std::string arg, dir;
    eval::LabelSet set;
};

std::string Join(const std::vector<std::string>& v) {
    std::string s;
    for (const auto& x : v) s += (s.empty() ? "" : ",") + x;
    return s;
}

std::string CommandLine(const RunOptions& o) {
    std::string cmd = "utto run --dataset " + o.data.dataset + " --root " + o.data.root +
                      " --split " + o.data.split + " --methods " + Join(o.methods) + " --out " +
                      o.out + " --shard " + std::to_string(o.shard_index) + "/" +
                      std::to_string(o.shard_count);
    if (!o.label_sets.empty()) cmd += " --labelsets " + Join(o.label_sets);
    if (!o.data.split_file.empty()) cmd += " --split-file " + o.data.split_file;
    if (!o.data.mapping.empty()) cmd += " --mapping " + o.data.mapping;
    cmd += " --convention " + o.eval.convention + " --max-dist " +
           std::to_string(o.eval.transfer.max_distance);
    if (!o.ground.empty()) cmd += " --ground " + Join(o.ground);
    return o.resume ? cmd + " --resume" : cmd;
}

/// The geometry-only copy of the reference mesh that methods read (no labels, no colour).
std::string PrepareGeometry(const DatasetScene& scene, const fs::path& work_dir) {
    const fs::path path = work_dir / "geometry.ply";
    if (fs::is_regular_file(path)) return path.string();
    fs::create_directories(work_dir);
    core::Scene mesh = utto::io::ReadPly(scene.reference);
    mesh.scalars.clear();
    mesh.face_scalars.clear();
    mesh.colors.resize(0, 3);
    utto::io::WritePly(path.string(), mesh);
    return path.string();
}

nlohmann::json SplitDocument(const SplitAggregate& agg, const RunOptions& o, size_t split_scenes) {
    EvalResult r;
    r.label_set = agg.label_set;
    r.confusion = agg.confusion;
    r.metrics = eval::ComputeMetrics(agg.confusion, agg.label_set,
                                     eval::ParseConvention(o.eval.convention));
    r.gt_points = agg.confusion.Evaluated() + agg.confusion.ignored;
    r.transfer_mode = "per scene";
    nlohmann::json doc = {{"dataset", agg.dataset},
                          {"method", agg.method},
                          {"split", o.data.split},
                          {"scenes_in_split", split_scenes},
                          {"scenes_finished", agg.scenes.size()},
                          {"complete", agg.scenes.size() == split_scenes},
                          {"scenes", agg.scenes}};
    doc.update(MetricsJson(r));
    return doc;
}

/// The ground truth of one scene for one label set, loaded by the first job that needs it.
struct GroundTruth {
    std::string path;
    EvalOptions options;
    std::optional<eval::io::LabelledVertices> labels;
};

/// `--ground`: grounds the committed prediction into <dir>/ground/ and scores its goals against
/// the reference (same frame: methods run on the reference's geometry).
void GroundJob(const RunOptions& o, const Method& method, const LabelSetArg& s,
               const std::string& prediction, const std::string& reference, const fs::path& dir) {
    GroundConfig g;
    g.map = prediction;
    g.classes = s.arg;
    g.queries = o.ground;
    g.out_dir = (dir / "ground").string();
    g.threads = o.threads;
    g.command_line = CommandLine(o);
    RunGround(g);
    EvalGroundConfig e;
    e.goals = {g.out_dir + "/goals.json"};
    e.gt = {reference};
    e.label_set = s.arg;
    e.align = "none";
    e.method = method.name;
    e.out = g.out_dir + "/metrics.json";
    e.command_line = CommandLine(o);
    RunEvalGround(e);
}

/// One (method, label set, scene) job: the method writes into a staged folder, its prediction is
/// scored, metrics.json is written and the folder committed; DONE is written last.
eval::Metrics RunJob(const RunOptions& o, const Method& method, const LabelSetArg& s,
                     const DatasetScene& scene, const std::string& geometry, const fs::path& dir,
                     GroundTruth* truth) {
    if (fs::exists(dir)) fs::remove_all(dir);  // a job that was killed before DONE
    if (!truth->labels) {
        std::tie(truth->path, truth->options) = GroundTruthSource(o.data, scene, s.set, o.eval);
        truth->labels = LoadGroundTruth(truth->path, s.set, truth->options);
    }
    utto::io::StagedOutputDir staged(dir);
    const std::string metrics_path = staged.Path("metrics.json");
    const fs::path staging = fs::path(metrics_path).parent_path();
    const fs::path work = fs::path(o.out) / "_work" / scene.id;
    const SceneInput input{o.data.dataset, scene.id,      geometry, scene.depth,
                           s.set,          work.string(), o.threads};
    const std::string pred = method.run(input, staging.string());
    const EvalResult r =
        EvaluateLabels(LoadPrediction(pred, s.set), *truth->labels, s.set, truth->options);
    nlohmann::json doc =
        utto::io::RunRecordHeader(o.command_line.empty() ? CommandLine(o) : o.command_line, false);
    doc["dataset"] = o.data.dataset;
    doc["method"] = method.name;
    doc["scene"] = scene.id;
    nlohmann::json pred_input = utto::io::DescribeInput(pred);
    const fs::path rel = fs::path(pred).lexically_relative(staging);
    if (!rel.empty() && *rel.begin() != "..") {
        pred_input["path"] = fs::absolute(dir / rel).string();  // where it is after Commit()
    }
    doc["inputs"] = {{"gt", utto::io::DescribeInput(truth->path)}, {"prediction", pred_input}};
    doc["parameters"] = {{"labelset", s.arg},
                         {"convention", o.eval.convention},
                         {"max_dist", o.eval.transfer.max_distance},
                         {"gt_format", truth->options.gt_format}};
    doc.update(MetricsJson(r));
    utto::io::WriteJson(metrics_path, doc);
    staged.Commit();
    if (!o.ground.empty())
        GroundJob(o, method, s, pred_input["path"].get<std::string>(), truth->path, dir);
    const std::string metrics = (dir / "metrics.json").string();
    utto::io::WriteJson((dir / kDoneMarker).string(),
                        {{"scene", scene.id},
                         {"method", method.name},
                         {"label_set", s.dir},
                         {"metrics_crc32", utto::io::FileCrc32(metrics)}});
    return r.metrics;
}

}  // namespace

void RunOptions::Validate() const {
    data.Validate();
    eval.Validate();
    if (methods.empty())
        throw core::ConfigError("--methods = '': expected a comma-separated list of methods");
    if (out.empty()) throw core::ConfigError("--out = '': expected a results folder");
    ShardScenes(0, shard_index, shard_count);
}

std::string RunSummary::BriefReport() const {
    return std::to_string(done) + " done, " + std::to_string(skipped) + " skipped, " +
           std::to_string(failed) + " failed (" + std::to_string(shard_scenes) + " of " +
           std::to_string(split_scenes) + " scenes in this shard)";
}

void ParseShard(const std::string& text, int* index, int* count) {
    const auto slash = text.find('/');
    auto parse = [&](std::string_view s, int* v) {
        const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), *v);
        return ec == std::errc() && p == s.data() + s.size() && !s.empty();
    };
    if (slash == std::string::npos || !parse(std::string_view(text).substr(0, slash), index) ||
        !parse(std::string_view(text).substr(slash + 1), count)) {
        throw core::ConfigError("--shard = '" + text + "': expected i/n, e.g. 0/8");
    }
    ShardScenes(0, *index, *count);
}

RunSummary RunSplit(const RunOptions& o, const MethodRegistry& registry,
                    const ProgressFunction& progress) {
    o.Validate();
    std::vector<const Method*> methods;
    std::set<std::string> names;
    for (const auto& name : o.methods) {
        if (!names.insert(name).second)
            throw core::ConfigError("--methods: '" + name + "' is listed twice");
        methods.push_back(&registry.Find(name));
    }
    std::vector<LabelSetArg> sets;
    std::set<std::string> set_dirs;
    for (const auto& arg : o.label_sets.empty() ? DefaultLabelSets(o.data.dataset) : o.label_sets) {
        LabelSetArg a{arg, LabelSetDirName(arg), eval::io::ResolveLabelSet(arg)};
        if (!set_dirs.insert(a.dir).second)
            throw core::ConfigError("--labelsets: '" + a.dir + "' is listed twice");
        sets.push_back(std::move(a));
    }
    const std::vector<DatasetScene> scenes = ListScenes(o.data);
    const std::vector<size_t> shard = ShardScenes(scenes.size(), o.shard_index, o.shard_count);
    for (const auto& s : sets)
        GroundTruthSource(o.data, scenes.front(), s.set, o.eval);  // needs --mapping?

    const fs::path out(o.out);
    if (fs::exists(out) && !fs::is_directory(out))
        throw core::FileError(o.out, "--out",
                              "exists and is not a folder (expected a folder for the run)");
    auto job_dir = [&](const Method* m, const LabelSetArg& s, const DatasetScene& scene) {
        return out / m->name / s.dir / scene.id;
    };
    if (!o.resume) {
        for (const size_t k : shard) {
            for (const auto& s : sets) {
                for (const Method* m : methods) {
                    const fs::path d = job_dir(m, s, scenes[k]);
                    if (fs::exists(d / kDoneMarker)) {
                        throw core::ConfigError(
                            "--out = " + o.out + ": already holds finished scenes (" + d.string() +
                            "); pass --resume to continue that run, or choose another --out");
                    }
                }
            }
        }
    }
    RunSummary summary;
    summary.split_scenes = scenes.size();
    summary.shard_scenes = shard.size();
    fs::create_directories(out / "_runs");
    const std::string record_path = (out / "_runs" /
                                     ("run-shard-" + std::to_string(o.shard_index) + "-of-" +
                                      std::to_string(o.shard_count) + ".json"))
                                        .string();
    nlohmann::json record =
        utto::io::RunRecordHeader(o.command_line.empty() ? CommandLine(o) : o.command_line, false);
    record["status"] = "running";
    record["parameters"] = {{"dataset", o.data.dataset},
                            {"split", o.data.split},
                            {"methods", o.methods},
                            {"convention", o.eval.convention},
                            {"max_dist", o.eval.transfer.max_distance},
                            {"ground", o.ground}};
    utto::io::WriteJson(record_path, record);

    size_t position = 0;
    for (const size_t k : shard) {
        const DatasetScene& scene = scenes[k];
        ++position;
        std::string geometry;
        std::string scene_error;
        try {
            geometry = PrepareGeometry(scene, out / "_work" / scene.id);
        } catch (const std::exception& e) {
            scene_error = e.what();
        }
        for (const auto& s : sets) {
            GroundTruth truth;
            for (const Method* method : methods) {
                const fs::path dir = job_dir(method, s, scene);
                const std::string job = method->name + "/" + s.dir + "/" + scene.id;
                const std::string where = "[" + std::to_string(position) + "/" +
                                          std::to_string(shard.size()) + "] " + job;
                if (fs::exists(dir / kDoneMarker)) {
                    ++summary.skipped;
                    if (progress) progress(where + ": finished before, skipped");
                    continue;
                }
                try {
                    if (!scene_error.empty()) throw core::Error(scene_error);
                    const eval::Metrics m = RunJob(o, *method, s, scene, geometry, dir, &truth);
                    ++summary.done;
                    if (progress) progress(where + ": " + m.BriefReport());
                } catch (const std::exception& e) {
                    ++summary.failed;
                    summary.failures.push_back(job + ": " + e.what());
                    if (progress) progress(where + ": FAILED: " + e.what());
                }
            }
        }
    }
    const auto aggregates = CollectFinished({o.out});
    for (const Method* m : methods) {
        for (const auto& s : sets) {
            const auto it = aggregates.find({o.data.dataset, m->name, s.dir});
            if (it == aggregates.end()) continue;
            nlohmann::json doc = SplitDocument(it->second, o, scenes.size());
            if (!o.ground.empty()) {
                GroundScores sum;
                for (const std::string& scene : it->second.scenes) {
                    const fs::path g = out / m->name / s.dir / scene / "ground" / "metrics.json";
                    if (fs::is_regular_file(g))
                        sum.Add(GroundScores::FromJson(utto::io::ReadJson(g.string())["ground"],
                                                       g.string()));
                }
                doc["ground"] = sum.ToJson();
                doc["ground_queries"] = o.ground;
            }
            utto::io::WriteJson((out / m->name / s.dir / "split.json").string(), doc);
        }
    }
    WriteResultsIndex((out / "index.html").string(), {o.out});
    record["status"] = "finished";
    record["summary"] = {{"done", summary.done},
                         {"skipped", summary.skipped},
                         {"failed", summary.failed},
                         {"failures", summary.failures},
                         {"shard_scenes", summary.shard_scenes},
                         {"split_scenes", summary.split_scenes}};
    utto::io::WriteJson(record_path, record);
    return summary;
}

}  // namespace utto::pipelines

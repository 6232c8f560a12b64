// `utto run` and `utto table` with methods registered by the test itself, on a small
// SynthRooms-layout dataset: per-scene outputs, one confusion per split, shards, resume.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>

#include "../common/temp_dir.hpp"
#include "utto/core/error.hpp"
#include "utto/io/ply.hpp"
#include "utto/io/provenance.hpp"
#include "utto/pipelines/run_split.hpp"
#include "utto/pipelines/split_results.hpp"
#include "utto/pipelines/table.hpp"

namespace utto::pipelines {
namespace {
namespace fs = std::filesystem;

constexpr int kScenes = 5;

std::string SceneId(int k) { return "room_" + std::to_string(k); }

// Scene k: a 12 x 12 grid; labels wall / floor / chair / table (NYU40 1, 2, 5, 7) by quadrant,
// and blinds (13, not in ScanNet20) on one row.
core::Scene MakeScene(int k) {
    core::Scene s;
    const int n = 12;
    s.positions.resize(n * n, 3);
    std::vector<double> label(static_cast<size_t>(n * n)), instance(static_cast<size_t>(n * n), 0);
    const double ids[4] = {1, 2, 5, 7};
    for (int i = 0; i < n * n; ++i) {
        const int x = i % n, y = i / n;
        s.positions.row(i) << 0.1f * static_cast<float>(x), 0.1f * static_cast<float>(y),
            0.01f * static_cast<float>(k);
        label[static_cast<size_t>(i)] =
            y == k ? 13 : ids[(x < n / 2 ? 0 : 1) + (y < n / 2 ? 0 : 2)];
    }
    s.scalars["label"] = label;
    s.scalars["instance"] = instance;
    return s;
}

struct Fixture {
    testing::TempDir dir;
    std::string root;
    std::map<std::string, int> calls;  // "method/scene/labelset" -> count
    std::string fail_scene;            // the noisy method throws on this scene while set
    MethodRegistry registry;

    Fixture() {
        root = dir.File("synth");
        for (int k = 0; k < kScenes; ++k) {
            fs::create_directories(root + "/" + SceneId(k));
            io::WritePly(root + "/" + SceneId(k) + "/" + SceneId(k) + "_gt.ply", MakeScene(k));
        }
        // Reads the geometry it is given (which must carry no labels) and predicts from the
        // dataset's ground truth with scene-dependent errors, on a shifted vertex set.
        registry.Register(
            {"noisy", "test method", [this](const SceneInput& in, const std::string& out) {
                 ++calls["noisy/" + in.scene_id + "/" + in.label_set.name];
                 if (in.scene_id == fail_scene) throw core::Error("noisy: failing on purpose");
                 const core::Scene geometry = io::ReadPly(in.geometry);
                 EXPECT_TRUE(geometry.scalars.empty());
                 core::Scene gt =
                     io::ReadPly(root + "/" + in.scene_id + "/" + in.scene_id + "_gt.ply");
                 auto& label = gt.scalars["label"];
                 const int k = in.scene_id.back() - '0';
                 for (size_t i = 0; i < label.size(); ++i) {
                     if (i % static_cast<size_t>(k + 3) == 0) label[i] = 2;
                 }
                 gt.positions.array() += 0.01f;
                 gt.scalars.erase("instance");
                 const std::string path = out + "/pred.ply";
                 io::WritePly(path, gt);
                 return path;
             }});
        registry.Register(
            {"wall", "everything is wall", [this](const SceneInput& in, const std::string& out) {
                 ++calls["wall/" + in.scene_id + "/" + in.label_set.name];
                 core::Scene g = io::ReadPly(in.geometry);
                 g.scalars["label"].assign(static_cast<size_t>(g.NumVertices()), 1.0);
                 const std::string path = out + "/pred.ply";
                 io::WritePly(path, g);
                 return path;
             }});
    }

    RunOptions Options(const std::string& out) const {
        RunOptions o;
        o.data.dataset = "synthrooms";
        o.data.root = root;
        o.methods = {"noisy", "wall"};
        o.out = out;
        return o;
    }
};

TEST(RunSplit, WritesPerSceneOutputsAndOneConfusionPerSplit) {
    Fixture f;
    const std::string out = f.dir.File("out");
    const RunSummary s = RunSplit(f.Options(out), f.registry);
    EXPECT_EQ(s.done, kScenes * 2 * 2);  // scenes x methods x (scannet20, scannet40)
    EXPECT_EQ(s.failed, 0);
    for (const char* set : {"scannet20", "scannet40"}) {
        eval::ConfusionMatrix sum;
        for (int k = 0; k < kScenes; ++k) {
            const std::string d = out + "/noisy/" + set + "/" + SceneId(k);
            ASSERT_TRUE(fs::exists(d + "/DONE")) << d;
            ASSERT_TRUE(fs::exists(d + "/pred.ply")) << d;
            const auto doc = io::ReadJson(d + "/metrics.json");
            EXPECT_EQ(doc["transfer"]["mode"], "nearest");
            EXPECT_EQ(doc["scene"], SceneId(k));
            EXPECT_EQ(doc["inputs"]["prediction"]["path"], fs::absolute(d + "/pred.ply").string());
            const auto stored = ReadStoredConfusion(doc, d);
            if (k == 0) sum = eval::ConfusionMatrix::Zero(stored.confusion.num_classes);
            sum.Add(stored.confusion);
        }
        const auto split = io::ReadJson(out + "/noisy/" + set + "/split.json");
        EXPECT_EQ(split["scenes_finished"], kScenes);
        EXPECT_TRUE(split["complete"].get<bool>());
        const auto agg = ReadStoredConfusion(split, "split.json");
        EXPECT_EQ(agg.confusion.counts, sum.counts);
        EXPECT_EQ(agg.confusion.ignored, sum.ignored);
        const auto m =
            eval::ComputeMetrics(sum, eval::BuiltinLabelSet(set), eval::Convention::kScanNet);
        EXPECT_DOUBLE_EQ(split["miou"].get<double>(), m.mean_iou);
    }
    // blinds (13) is ignored under ScanNet20 but evaluated under ScanNet40
    const auto s20 = io::ReadJson(out + "/noisy/scannet20/split.json");
    const auto s40 = io::ReadJson(out + "/noisy/scannet40/split.json");
    EXPECT_EQ(s20["num_ignored"], kScenes * 12);
    EXPECT_EQ(s40["num_ignored"], 0);
    EXPECT_TRUE(fs::exists(out + "/_runs/run-shard-0-of-1.json"));

    const Table t = BuildTable({out}, {});
    EXPECT_EQ(t.methods, (std::vector<std::string>{"noisy", "wall"}));
    EXPECT_EQ(t.columns,
              (std::vector<std::string>{"SynthRooms/scannet20", "SynthRooms/scannet40"}));
    EXPECT_NEAR(t.cells.at({"noisy", "SynthRooms/scannet20"}).miou,
                100.0 * s20["miou"].get<double>(), 1e-9);
    EXPECT_EQ(t.cells.at({"wall", "SynthRooms/scannet40"}).scenes, static_cast<size_t>(kScenes));
    const std::string md = TableMarkdown(t);
    EXPECT_NE(md.find("| Method | SynthRooms/scannet20 mIoU | SynthRooms/scannet20 mAcc |"),
              std::string::npos)
        << md;
    const std::string csv = TableCsv(t);
    EXPECT_EQ(
        csv.substr(0, csv.find('\n')),
        "method,SynthRooms/scannet20 mIoU,SynthRooms/scannet20 mAcc,SynthRooms/scannet40 mIoU,"
        "SynthRooms/scannet40 mAcc,SynthRooms/scannet20 scenes,SynthRooms/scannet40 scenes");
    // The run record: the folder read, the convention, each cell's figures and summed scenes.
    const auto rec = nlohmann::json::parse(TableJson(t, "utto table " + out));
    EXPECT_EQ(rec["command"], "utto table " + out);
    EXPECT_EQ(rec["run_dirs"], nlohmann::json::array({out}));
    EXPECT_EQ(rec["convention"], "scannet");
    ASSERT_EQ(rec["cells"].size(), t.cells.size());
    for (const auto& c : rec["cells"]) {
        const TableCell& cell =
            t.cells.at({c["method"].get<std::string>(), c["column"].get<std::string>()});
        EXPECT_DOUBLE_EQ(c["miou_percent"].get<double>(), cell.miou);
        EXPECT_DOUBLE_EQ(c["macc_percent"].get<double>(), cell.macc);
        EXPECT_EQ(c["scenes"].size(), cell.scenes);
        EXPECT_EQ(c["scenes"].get<std::vector<std::string>>(), cell.scene_ids);
    }
}

TEST(RunSplit, ShardsPartitionTheSplitAndAggregateToTheSameTable) {
    Fixture f;
    const std::string full = f.dir.File("full"), sharded = f.dir.File("sharded");
    RunSplit(f.Options(full), f.registry);
    f.calls.clear();
    std::vector<std::string> separate;
    for (int i = 0; i < 3; ++i) {
        RunOptions o = f.Options(sharded);
        o.shard_index = i;
        o.shard_count = 3;
        const RunSummary s = RunSplit(o, f.registry);
        EXPECT_EQ(s.shard_scenes, ShardScenes(kScenes, i, 3).size());
        RunOptions p = f.Options(f.dir.File("part" + std::to_string(i)));
        p.shard_index = i;
        p.shard_count = 3;
        RunSplit(p, f.registry);
        separate.push_back(p.out);
    }
    for (const auto& [job, n] : f.calls)
        EXPECT_EQ(n, 2) << job;  // once per shard run into each folder
    EXPECT_EQ(f.calls.size(), static_cast<size_t>(kScenes * 2 * 2));
    const Table a = BuildTable({full}, {}), b = BuildTable({sharded}, {}),
                c = BuildTable(separate, {});
    for (const auto& [key, cell] : a.cells) {
        EXPECT_DOUBLE_EQ(b.cells.at(key).miou, cell.miou);
        EXPECT_DOUBLE_EQ(c.cells.at(key).macc, cell.macc);
        EXPECT_EQ(c.cells.at(key).scenes, cell.scenes);
    }
    // the same folder twice counts once; openscene recomputes from the same matrices
    const Table twice = BuildTable({full, full}, {});
    EXPECT_EQ(twice.cells.at({"noisy", "SynthRooms/scannet20"}).scenes,
              static_cast<size_t>(kScenes));
    TableOptions os;
    os.convention = "openscene";
    EXPECT_NO_THROW(BuildTable({full}, os));
}

TEST(RunSplit, ResumeNeverRedoesFinishedScenes) {
    Fixture f;
    const std::string out = f.dir.File("out");
    f.fail_scene = SceneId(2);
    RunOptions o = f.Options(out);
    o.methods = {"noisy"};
    o.label_sets = {"scannet20"};
    const RunSummary first = RunSplit(o, f.registry);
    EXPECT_EQ(first.done, kScenes - 1);
    EXPECT_EQ(first.failed, 1);
    EXPECT_FALSE(fs::exists(out + "/noisy/scannet20/" + SceneId(2)));  // nothing half-written
    EXPECT_FALSE(io::ReadJson(out + "/noisy/scannet20/split.json")["complete"].get<bool>());
    // A scene folder left by a killed run (no DONE) is redone.
    fs::create_directories(out + "/noisy/scannet20/" + SceneId(2) + "/junk");
    EXPECT_THROW(RunSplit(o, f.registry), core::ConfigError);  // finished scenes and no --resume
    f.fail_scene.clear();
    f.calls.clear();
    o.resume = true;
    const RunSummary second = RunSplit(o, f.registry);
    EXPECT_EQ(second.skipped, kScenes - 1);
    EXPECT_EQ(second.done, 1);
    EXPECT_EQ(f.calls.size(), 1u);
    EXPECT_EQ(f.calls.begin()->first, "noisy/" + SceneId(2) + "/scannet20");
    EXPECT_FALSE(fs::exists(out + "/noisy/scannet20/" + SceneId(2) + "/junk"));
    EXPECT_TRUE(io::ReadJson(out + "/noisy/scannet20/split.json")["complete"].get<bool>());
}

TEST(RunSplit, BadOptionsFailBeforeWritingAnything) {
    Fixture f;
    const std::string out = f.dir.File("out");
    RunOptions o = f.Options(out);
    o.methods = {"noisy", "refine-but-not-registered"};
    try {
        RunSplit(o, f.registry);
        FAIL();
    } catch (const core::ConfigError& e) {
        EXPECT_NE(std::string(e.what()).find("unknown method 'refine-but-not-registered'"),
                  std::string::npos);
        EXPECT_NE(std::string(e.what()).find("noisy, wall"), std::string::npos) << e.what();
    }
    o = f.Options(out);
    o.label_sets = {"scannet21"};
    EXPECT_THROW(RunSplit(o, f.registry), core::ConfigError);
    o = f.Options(out);
    o.data.dataset = "replica";
    EXPECT_THROW(RunSplit(o, f.registry), core::ConfigError);
    o = f.Options(out);
    o.data.split_file = f.dir.File("list.txt");
    testing::WriteBytes(o.data.split_file, "room_0\nroom_9\n");
    EXPECT_THROW(RunSplit(o, f.registry), core::FileError);  // room_9 does not exist
    o = f.Options(out);
    o.data.dataset = "matterport";
    EXPECT_THROW(RunSplit(o, f.registry), core::FileError);  // no split list
    EXPECT_FALSE(fs::exists(out));
    EXPECT_THROW(BuildTable({f.dir.File("nothing")}, {}), core::FileError);
}

TEST(Shards, DeterministicRoundRobin) {
    EXPECT_EQ(ShardScenes(10, 1, 3), (std::vector<size_t>{1, 4, 7}));
    EXPECT_EQ(ShardScenes(2, 2, 3), (std::vector<size_t>{}));
    int i = 0, n = 0;
    ParseShard("3/8", &i, &n);
    EXPECT_EQ(i, 3);
    EXPECT_EQ(n, 8);
    EXPECT_THROW(ParseShard("8/8", &i, &n), core::ConfigError);
    EXPECT_THROW(ParseShard("1-4", &i, &n), core::ConfigError);
    EXPECT_THROW(ParseShard("-1/4", &i, &n), core::ConfigError);
    MethodRegistry r;
    EXPECT_THROW(r.Register({"a/b", "",
                             [](const SceneInput&, const std::string&) { return std::string(); }}),
                 core::Error);
    EXPECT_THROW(r.Register({"x", "", nullptr}), core::Error);
}

}  // namespace
}  // namespace utto::pipelines

// `utto run` on hand-made ScanNet and Matterport3D layouts: scene listing, ground-truth sources
// (labels.ply, the raw aggregation through the real ScanNet TSV, Matterport face categories through
// the real category_mapping.tsv) and Table 1's column titles.
#include <gtest/gtest.h>

#include <filesystem>

#include "../common/data_dir.hpp"
#include "../common/temp_dir.hpp"
#include "utto/core/error.hpp"
#include "utto/io/ply.hpp"
#include "utto/io/provenance.hpp"
#include "utto/pipelines/datasets.hpp"
#include "utto/pipelines/run_split.hpp"
#include "utto/pipelines/table.hpp"

namespace utto::pipelines {
namespace {
namespace fs = std::filesystem;

core::Scene Strip(int n) {
    core::Scene s;
    s.positions.resize(n, 3);
    for (int i = 0; i < n; ++i) s.positions.row(i) << 0.1f * static_cast<float>(i), 0.0f, 0.0f;
    s.faces.resize(n - 2, 3);
    for (int i = 0; i + 2 < n; ++i) s.faces.row(i) << i, i + 1, i + 2;
    return s;
}

// Predicts wall (NYU40 1 = ScanNet200 1) everywhere, on the geometry it is given.
MethodRegistry WallEverywhere() {
    MethodRegistry r;
    r.Register({"wall", "", [](const SceneInput& in, const std::string& out) {
                    core::Scene g = io::ReadPly(in.geometry);
                    EXPECT_TRUE(g.scalars.empty() && g.face_scalars.empty());
                    g.scalars["label"].assign(static_cast<size_t>(g.NumVertices()), 1.0);
                    io::WritePly(out + "/pred.ply", g);
                    return out + "/pred.ply";
                }});
    return r;
}

TEST(Datasets, ScanNetLayoutWithNyu40AndScanNet200GroundTruth) {
    UTTO_REQUIRE_DATA("labels/openscene/scannetv2-labels.combined.tsv");
    testing::TempDir dir;
    const std::string root = dir.File("scannet");
    const std::vector<std::string> ids = {"scene0011_00", "scene0015_00"};
    for (const auto& id : ids) {
        const std::string d = root + "/scans/" + id + "/";
        fs::create_directories(d);
        io::WritePly(d + id + "_vh_clean_2.ply", Strip(6));
        core::Scene labelled = Strip(6);
        labelled.scalars["label"] = {1, 1, 5, 5, 0, 13};  // wall, wall, chair, chair, none, blinds
        io::WritePly(d + id + "_vh_clean_2.labels.ply", labelled);
        testing::WriteBytes(d + id + "_vh_clean_2.0.010000.segs.json",
                            R"({"segIndices": [0, 0, 1, 1, 2, 3]})");
        testing::WriteBytes(d + id + ".aggregation.json", R"({"segGroups": [
            {"label": "wall", "segments": [0]}, {"label": "chair", "segments": [1]},
            {"label": "blinds", "segments": [3]}]})");
    }
    testing::WriteBytes(root + "/scannetv2_val.txt", "scene0011_00\nscene0015_00\n");
    DatasetOptions d;
    d.dataset = "scannet";
    d.root = root;
    const auto scenes = ListScenes(d);
    ASSERT_EQ(scenes.size(), 2u);
    EXPECT_EQ(scenes[1].id, "scene0015_00");

    RunOptions o;
    o.data = d;
    o.methods = {"wall"};
    o.out = dir.File("out");
    EXPECT_THROW(RunSplit(o, WallEverywhere()), core::ConfigError);  // scannet200 needs --mapping
    EXPECT_FALSE(fs::exists(o.out));
    o.data.mapping = testing::DataDir() + "/labels/openscene/scannetv2-labels.combined.tsv";
    const RunSummary s = RunSplit(o, WallEverywhere());
    EXPECT_EQ(s.done, 6);
    EXPECT_EQ(s.failed, 0) << (s.failures.empty() ? "" : s.failures.front());
    // ScanNet20: wall TP 2 per scene, chair FN 2; blinds (13) ignored. ScanNet40: blinds evaluated.
    const auto s20 = io::ReadJson(o.out + "/wall/scannet20/split.json");
    EXPECT_DOUBLE_EQ(s20["miou"].get<double>(),
                     (2.0 / 4.0 + 0.0) / 2.0);  // wall: TP 4, FP 4; chair 0
    EXPECT_EQ(s20["num_ignored"], 4);
    const auto s40 = io::ReadJson(o.out + "/wall/scannet40/split.json");
    EXPECT_EQ(s40["num_ignored"], 2);
    // ScanNet200 from the aggregation: wall 1, chair 2, blinds 86 (all evaluated).
    const auto s200 = io::ReadJson(o.out + "/wall/scannet200/split.json");
    EXPECT_EQ(s200["classes"][0]["gt_points"], 4);  // wall
    EXPECT_EQ(s200["classes"][1]["gt_points"], 4);  // chair
    const Table t = BuildTable({o.out}, {});
    EXPECT_EQ(t.columns, (std::vector<std::string>{"ScanNet20", "ScanNet40", "ScanNet200"}));
}

TEST(Datasets, MatterportRegionsVoteFaceCategories) {
    UTTO_REQUIRE_DATA("labels/matterport/category_mapping.tsv");
    testing::TempDir dir;
    const std::string root = dir.File("mp");
    const std::string house = "2t7WUuJeko7";
    // The download's nested layout: <house>/region_segmentations/<house>/region_segmentations/
    const std::string seg =
        root + "/" + house + "/region_segmentations/" + house + "/region_segmentations/";
    fs::create_directories(seg);
    for (int r : {0, 1, 10}) {
        core::Scene s = Strip(5);                   // faces (0,1,2) (1,2,3) (2,3,4)
        s.face_scalars["category_id"] = {1, 1, 2};  // wall, wall, door (nyu40 1, 1, 8)
        io::WritePly(seg + "region" + std::to_string(r) + ".ply", s);
    }
    testing::WriteBytes(root + "/scenes_val.txt", house + "\n");
    RunOptions o;
    o.data.dataset = "matterport";
    o.data.root = root;
    o.methods = {"wall"};
    o.out = dir.File("out");
    EXPECT_THROW(RunSplit(o, WallEverywhere()), core::ConfigError);  // needs --mapping
    o.data.mapping = testing::DataDir() + "/labels/matterport/category_mapping.tsv";
    const auto scenes = ListScenes(o.data);
    ASSERT_EQ(scenes.size(), 3u);
    EXPECT_EQ(scenes[2].id, house + "_region10");  // numeric region order
    const RunSummary s = RunSplit(o, WallEverywhere());
    EXPECT_EQ(s.done, 3);
    // votes: v0 wall, v1 wall, v2 wall(2) door(1) -> wall, v3 wall/door tie -> wall (first in the
    // matterport21 order), v4 door
    const auto doc = io::ReadJson(o.out + "/wall/matterport21/" + house + "_region0/metrics.json");
    EXPECT_EQ(doc["classes"][0]["gt_points"], 4);
    EXPECT_EQ(doc["classes"][7]["gt_points"], 1);  // door is the 8th class
    const Table t = BuildTable({o.out}, {});
    EXPECT_EQ(t.columns, (std::vector<std::string>{"Matterport3D"}));
    EXPECT_NEAR(t.cells.at({"wall", "Matterport3D"}).macc, 50.0, 1e-9);
}

}  // namespace
}  // namespace utto::pipelines

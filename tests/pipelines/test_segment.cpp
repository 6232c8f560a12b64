// `utto segment` end to end with a tiny real TorchScript backbone scripted during the test: its
// embedding of a vertex is the (one-hot) text embedding of the class of its height band, so the
// labels are known; plus `utto run --methods segment,backbone` on two tiny SynthRooms scenes.
#include <gtest/gtest.h>

#include <filesystem>

#include "../common/temp_dir.hpp"
#include "../models/python_helper.hpp"
#include "utto/core/error.hpp"
#include "utto/eval/label_set.hpp"
#include "utto/io/npy.hpp"
#include "utto/io/ply.hpp"
#include "utto/io/provenance.hpp"
#include "utto/models/colormap.hpp"
#include "utto/pipelines/run_split.hpp"
#include "utto/pipelines/segment.hpp"
#include "utto/pipelines/synth.hpp"
#include "utto/pipelines/table.hpp"
#include "utto/render/top_view.hpp"

namespace utto::pipelines {
namespace {
namespace fs = std::filesystem;

// Height bands: z < 0.25 floor (ScanNet20 index 1), < 0.75 chair (4), < 1.25 table (6), else wall
// (0).
constexpr const char* kBandModel = R"PY(
import sys, torch
class Band(torch.nn.Module):
    def forward(self, positions: torch.Tensor, normals: torch.Tensor) -> torch.Tensor:
        z = positions[:, 2]
        idx = torch.zeros(z.shape[0], dtype=torch.long)
        idx = idx.masked_fill(z < 1.25, 6).masked_fill(z < 0.75, 4).masked_fill(z < 0.25, 1)
        return torch.nn.functional.one_hot(idx, 20).float() + 0.05
torch.jit.script(Band()).save(sys.argv[1])
)PY";

constexpr float kHeights[4] = {0.0f, 0.5f, 1.0f, 1.5f};
constexpr int kExpectedNyu[4] = {2, 5, 7, 1};  // floor, chair, table, wall
constexpr int kExpectedIndex[4] = {1, 4, 6, 0};
constexpr int kGrid = 12;

/// Four horizontal 1 m x 1 m triangulated plates side by side, at the four band heights; no
/// normals.
core::Scene MakePlates() {
    core::Scene s;
    s.positions.resize(4 * kGrid * kGrid, 3);
    s.faces.resize(4 * 2 * (kGrid - 1) * (kGrid - 1), 3);
    int f = 0;
    for (int p = 0; p < 4; ++p) {
        const int base = p * kGrid * kGrid;
        for (int i = 0; i < kGrid * kGrid; ++i) {
            s.positions.row(base + i)
                << 1.3f * static_cast<float>(p) + static_cast<float>(i % kGrid) / (kGrid - 1),
                static_cast<float>(i / kGrid) / (kGrid - 1), kHeights[p];
        }
        for (int y = 0; y + 1 < kGrid; ++y) {
            for (int x = 0; x + 1 < kGrid; ++x) {
                const int a = base + y * kGrid + x;
                s.faces.row(f++) << a, a + 1, a + kGrid + 1;
                s.faces.row(f++) << a, a + kGrid + 1, a + kGrid;
            }
        }
    }
    return s;
}

struct Fixture {
    testing::TempDir dir;
    std::string scene = dir.File("plates.ply");
    std::string model = dir.File("band.pt");
    std::string text;  // table: spec with the ScanNet20 names
    eval::LabelSet set = eval::BuiltinLabelSet("scannet20");

    Fixture() {
        io::WritePly(scene, MakePlates());
        EXPECT_EQ(testing::RunPython(dir, "band.py", kBandModel, model), 0);
        std::string names;
        for (const auto& n : set.names) names += n + "\n";
        testing::WriteBytes(dir.File("names.txt"), names);
        const core::MatrixXfR t = core::MatrixXfR::Identity(20, 20);
        io::WriteNpy(dir.File("text.npy"), t);
        text = "table:" + dir.File("text.npy") + "," + dir.File("names.txt");
    }
    SegmentConfig Config(const std::string& out) const {
        SegmentConfig c;
        c.scene = scene;
        c.out_dir = dir.File(out);
        c.backbone = "torchscript:" + model;
        c.text_encoder = text;
        c.image_encoder = "none";
        return c;
    }
};

TEST(Segment, LabelsFollowTheBackboneAndOutputsHaveTheirShapes) {
    Fixture f;
    const SegmentReport r = RunSegment(f.Config("out"));
    const int64_t n = 4 * kGrid * kGrid;
    EXPECT_EQ(r.vertices, n);
    EXPECT_EQ(r.views, 8);
    EXPECT_EQ(r.classes, 20);
    const core::Scene labels = io::ReadPly(f.dir.File("out/labels.ply"));
    ASSERT_EQ(labels.NumVertices(), n);
    ASSERT_TRUE(labels.HasNormals());  // estimated from the faces
    const auto& label = labels.scalars.at("label");
    const auto& u = labels.scalars.at("uncertainty");
    const auto& conf = labels.scalars.at("confidence");
    for (int64_t v = 0; v < n; ++v) {
        const auto i = static_cast<size_t>(v);
        ASSERT_EQ(label[i], kExpectedNyu[v / (kGrid * kGrid)]) << "vertex " << v;
        EXPECT_GE(u[i], 0.0);
        EXPECT_LE(u[i], 1.0);
        EXPECT_GT(conf[i], 1.0 / 20);
    }
    const core::MatrixXfR probs = io::ReadNpyMatrix(f.dir.File("out/probs.npy"), "probs");
    const core::MatrixXfR unary = io::ReadNpyMatrix(f.dir.File("out/unary.npy"), "unary");
    ASSERT_EQ(probs.rows(), n);
    ASSERT_EQ(probs.cols(), 20);
    ASSERT_EQ(unary.rows(), n);
    EXPECT_NEAR((probs.rowwise().sum().array() - 1.0f).abs().maxCoeff(), 0.0f, 1e-4f);

    // Palette and uncertainty colours.
    const core::Scene pal =
        io::ReadPly(f.dir.File("out/labels_palette.ply"), io::PlyReadOptions{true});
    const core::Scene unc =
        io::ReadPly(f.dir.File("out/uncertainty.ply"), io::PlyReadOptions{true});
    ASSERT_TRUE(pal.HasColors());
    ASSERT_TRUE(unc.HasColors());
    for (int64_t v = 0; v < n; v += 37) {
        const auto& c = f.set.colors[static_cast<size_t>(kExpectedIndex[v / (kGrid * kGrid)])];
        EXPECT_EQ(pal.colors(v, 0), c[0]);
        EXPECT_EQ(pal.colors(v, 1), c[1]);
        EXPECT_EQ(pal.colors(v, 2), c[2]);
        const auto t = models::TurboRgb8(static_cast<float>(u[static_cast<size_t>(v)]));
        EXPECT_NEAR(unc.colors(v, 0), t[0], 1);
        EXPECT_NEAR(unc.colors(v, 2), t[2], 1);
    }

    // Top-down PNGs decode; the centre of each plate below the cut has its class colour.
    const render::Rgb8Image top = render::ReadRgbPng(f.dir.File("out/labels_top.png"));
    EXPECT_GT(top.width, top.height);  // 5.0 m x 1.0 m from above
    const render::Rgb8Image utop = render::ReadRgbPng(f.dir.File("out/uncertainty_top.png"));
    EXPECT_EQ(utop.width, top.width);
    const float scale = static_cast<float>(800 - 1) / 4.9f;
    for (int p = 0; p < 4; ++p) {
        const int x = static_cast<int>((1.3f * static_cast<float>(p) + 0.5f) * scale);
        const int y = static_cast<int>(0.5f * scale);
        const uint8_t* px = top.rgb.data() + (static_cast<size_t>(y) * top.width + x) * 3;
        // The top plate (z = 1.5) lies above the cut plane at 85% of the height: background.
        const std::array<uint8_t, 3> white{255, 255, 255};
        const auto& c = p == 3 ? white : f.set.colors[static_cast<size_t>(kExpectedIndex[p])];
        EXPECT_EQ(px[0], c[0]) << "plate " << p;
        EXPECT_EQ(px[1], c[1]) << "plate " << p;
        EXPECT_EQ(px[2], c[2]) << "plate " << p;
    }
    const auto doc = io::ReadJson(f.dir.File("out/run.json"));
    EXPECT_EQ(doc["parameters"]["views"], 8);
    EXPECT_EQ(doc["parameters"]["num_templates"], 80);
    EXPECT_EQ(doc["parameters"]["refine"],
              f.Config("out").refine.ToJson());  // the same block as utto refine's
    EXPECT_TRUE(doc["solver"].contains("restarts"));
    for (const char* k : {"tta_aggregation", "text_prototypes", "consistency", "backbone", "phi"}) {
        EXPECT_TRUE(doc["time_s"].contains(k)) << k;
    }
    EXPECT_EQ(doc["class_ids"][1], 2);
}

// floor (ScanNet20 index 1) where the normal points up, wall (0) where it points down.
constexpr const char* kUpModel = R"PY(
import sys, torch
class Up(torch.nn.Module):
    def forward(self, positions: torch.Tensor, normals: torch.Tensor) -> torch.Tensor:
        idx = (normals[:, 2] > 0).long()
        return torch.nn.functional.one_hot(idx, 20).float() + 0.05
torch.jit.script(Up()).save(sys.argv[1])
)PY";

TEST(Segment, AsCloudDropsFacesAndOrientsTheEstimatedNormals) {
    // The plates as a point cloud: no faces, no normals. Their PCA normals have arbitrary signs;
    // oriented towards free space (open above), every one points up, so a backbone that reads the
    // normal's sign calls every vertex floor, with and without UTTO.
    Fixture f;
    const std::string up = f.dir.File("up.pt");
    ASSERT_EQ(testing::RunPython(f.dir, "up.py", kUpModel, up), 0);
    for (const bool no_utto : {true, false}) {
        SegmentConfig c = f.Config(no_utto ? "cloud_base" : "cloud_utto");
        c.backbone = "torchscript:" + up;
        c.as_cloud = true;
        c.no_utto = no_utto;
        RunSegment(c);
        const core::Scene labels = io::ReadPly(c.out_dir + "/labels.ply");
        EXPECT_EQ(labels.faces.rows(), 0);
        ASSERT_EQ(labels.NumVertices(), 4 * kGrid * kGrid);
        for (int64_t v = 0; v < labels.NumVertices(); ++v)
            ASSERT_EQ(labels.scalars.at("label")[static_cast<size_t>(v)], 2) << v;  // NYU40 floor
        const auto doc = io::ReadJson(c.out_dir + "/run.json");
        EXPECT_EQ(doc["parameters"]["as_cloud"], true);
        bool noted = false;
        for (const auto& note : doc["notes"])
            noted = noted || note.get<std::string>().find("oriented towards free space") !=
                                 std::string::npos;
        EXPECT_TRUE(noted);
    }
    // The mesh itself keeps its faces.
    SegmentConfig mesh = f.Config("mesh");
    mesh.backbone = "torchscript:" + up;
    mesh.no_utto = true;
    RunSegment(mesh);
    EXPECT_GT(io::ReadPly(mesh.out_dir + "/labels.ply").faces.rows(), 0);
}

TEST(Segment, NoUttoIsOneViewOneTemplateAndInlineClassesUseTheirOrder) {
    Fixture f;
    SegmentConfig c = f.Config("base");
    c.no_utto = true;
    c.classes = "wall, floor,chair,table";
    const SegmentReport r = RunSegment(c);
    EXPECT_EQ(r.views, 1);
    EXPECT_EQ(r.templates, 1);
    const auto doc = io::ReadJson(f.dir.File("base/run.json"));
    EXPECT_EQ(doc["parameters"]["mode"], "backbone");
    EXPECT_EQ(doc["parameters"]["templates"], "single");
    const core::Scene labels = io::ReadPly(f.dir.File("base/labels.ply"));
    const int inline_ids[4] = {1, 2, 3,
                               0};  // floor, chair, table, wall in "wall,floor,chair,table"
    for (int64_t v = 0; v < labels.NumVertices(); ++v) {
        ASSERT_EQ(labels.scalars.at("label")[static_cast<size_t>(v)],
                  inline_ids[v / (kGrid * kGrid)]);
    }
    EXPECT_EQ(io::ReadNpyMatrix(f.dir.File("base/probs.npy"), "p").cols(), 4);
}

TEST(Segment, BadInputIsAClearErrorAndWritesNothing) {
    Fixture f;
    auto fails = [&](SegmentConfig c, const std::string& needle) {
        try {
            RunSegment(c);
            ADD_FAILURE() << "no error for " << needle;
        } catch (const core::Error& e) {
            EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
        }
        EXPECT_FALSE(fs::exists(c.out_dir)) << needle;
    };
    SegmentConfig c = f.Config("bad");
    c.classes = "scannet21";
    fails(c, "unknown label set");
    c.classes = " , ,";
    fails(c, "empty class list");
    c.classes = "scannet20";
    testing::WriteBytes(f.dir.File("broken.ply"),
                        "ply\nformat ascii 1.0\nelement vertex 3\nend_header\n1 2\n");
    c.scene = f.dir.File("broken.ply");
    fails(c, "broken.ply");
    c.scene = f.scene;
    c.backbone = "torchscript:" + f.dir.File("missing.pt");
    fails(c, "missing.pt");
    for (const auto& e : fs::directory_iterator(f.dir.path())) {
        EXPECT_EQ(e.path().filename().string().find("staging"), std::string::npos) << e.path();
    }
}

TEST(Segment, RunSplitWithSegmentAndBackboneMethodsGivesTableOne) {
    Fixture f;
    SynthConfig sc;
    sc.out_dir = f.dir.File("synth");
    sc.first_seed = 3;
    sc.count = 2;
    sc.trajectory.frames = 2;
    sc.camera = render::PinholeIntrinsics{}.Resized(64, 48);
    sc.room.max_edge_m = 0.25;
    RunSynth(sc);
    RunOptions o;
    o.data.dataset = "synthrooms";
    o.data.root = sc.out_dir;
    o.methods = {"segment", "backbone"};
    o.label_sets = {"scannet20"};
    o.out = f.dir.File("results");
    const MethodRegistry registry = BuiltinMethods({"torchscript:" + f.model, f.text, "none", ""});
    const RunSummary s = RunSplit(o, registry);
    EXPECT_EQ(s.failed, 0) << (s.failures.empty() ? "" : s.failures.front());
    EXPECT_EQ(s.done, 4);
    for (const char* m : {"segment", "backbone"}) {
        for (const char* scene : {"synth_000003", "synth_000004"}) {
            const std::string d = o.out + "/" + m + "/scannet20/" + scene;
            EXPECT_TRUE(fs::exists(d + "/labels.ply")) << d;
            EXPECT_TRUE(fs::exists(d + "/labels_top.png")) << d;
            EXPECT_TRUE(fs::exists(d + "/metrics.json")) << d;
        }
    }
    const Table t = BuildTable({o.out}, TableOptions{});
    EXPECT_EQ(t.methods.size(), 2U);
    ASSERT_EQ(t.columns.size(), 1U);
    const std::string md = TableMarkdown(t);
    EXPECT_NE(md.find("segment"), std::string::npos);
    EXPECT_NE(md.find("backbone"), std::string::npos);
    EXPECT_NE(md.find("mIoU"), std::string::npos);
    for (const auto& m : t.methods) {
        const TableCell& cell = t.cells.at({m, t.columns[0]});
        EXPECT_EQ(cell.scenes, 2U);
        EXPECT_GT(cell.miou, 0.0);  // floor and walls fall in their bands
        EXPECT_LE(cell.macc, 100.0);
    }
}

}  // namespace
}  // namespace utto::pipelines

// 2D-to-3D fusion (`utto fuse2d`): the projection and occlusion rule on an analytic scene, then a
// SynthRooms room's own scan with label maps rendered from its ground truth (the oracle), the same
// maps corrupted in 30% of their pixels, feature maps with UTTO on top, poses from the room's own
// reconstruction against the dataset's, and bad input.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <filesystem>
#include <fstream>
#include <random>

#include "../common/temp_dir.hpp"
#include "../support/label_maps.hpp"
#include "utto/core/error.hpp"
#include "utto/eval/label_set.hpp"
#include "utto/io/npy.hpp"
#include "utto/io/ply.hpp"
#include "utto/io/provenance.hpp"
#include "utto/pipelines/evaluate.hpp"
#include "utto/pipelines/fuse2d.hpp"
#include "utto/pipelines/methods.hpp"
#include "utto/pipelines/reconstruct.hpp"
#include "utto/pipelines/run_split.hpp"
#include "utto/pipelines/segment.hpp"
#include "utto/pipelines/synth.hpp"
#include "utto/recon/io/ground_truth.hpp"
#include "utto/recon/io/png16.hpp"
#include "utto/render/depth_renderer.hpp"

namespace utto::pipelines {
namespace {
namespace fs = std::filesystem;

// --- The projection rule on an analytic scene ------------------------------------------------

// A camera at the origin looking down +z (OpenCV axes); the depth image sees a plate at z = 1 m
// over the middle third of the image and a wall at z = 2 m elsewhere.
recon::Intrinsics Camera() {
    recon::Intrinsics k;
    k.width = 90;
    k.height = 60;
    k.fx = k.fy = 60.0;
    k.cx = 44.5;
    k.cy = 29.5;
    return k;
}

recon::DepthImage PlateAndWall(const recon::Intrinsics& k) {
    recon::DepthImage d;
    d.width = k.width;
    d.height = k.height;
    d.depth.assign(static_cast<size_t>(k.width * k.height), 2.0f);
    for (int y = 0; y < k.height; ++y)
        for (int x = 30; x < 60; ++x) d.depth[static_cast<size_t>(y * k.width + x)] = 1.0f;
    return d;
}

/// The point at pixel (u, v) of the depth image at depth z.
Eigen::RowVector3f At(const recon::Intrinsics& k, double u, double v, double z) {
    return {static_cast<float>((u - k.cx) / k.fx * z), static_cast<float>((v - k.cy) / k.fy * z),
            static_cast<float>(z)};
}

TEST(FramePixels, KeepsWhatTheDepthShowsAndDropsWhatItHides) {
    const recon::Intrinsics k = Camera();
    const recon::DepthImage depth = PlateAndWall(k);
    FusionOptions o;
    o.width = 45;  // the 2D input at half the depth's size
    o.height = 30;
    o.border = 2;
    o.depth_tolerance = 0.1;
    core::Points3f p(8, 3);
    p.row(0) = At(k, 45.0, 30.0, 1.0);   // on the plate
    p.row(1) = At(k, 45.0, 30.0, 2.0);   // on the wall, behind the plate: hidden
    p.row(2) = At(k, 10.0, 30.0, 2.0);   // on the wall beside the plate
    p.row(3) = At(k, 10.0, 30.0, 1.95);  // 5 cm in front of the wall: within 10% of 2 m
    p.row(4) = At(k, 10.0, 30.0, 1.6);   // 40 cm in front: beyond the tolerance
    p.row(5) = At(k, 1.0, 30.0, 2.0);    // inside the border (2D pixel 0)
    p.row(6) << 0.0f, 0.0f, -1.0f;       // behind the camera
    p.row(7) = At(k, 120.0, 30.0, 2.0);  // outside the image
    std::vector<int32_t> pixel;
    FramePixels(p, Eigen::Matrix4d::Identity(), depth, k, o, &pixel);
    // 2D pixel of depth pixel (u, v): floor((u + 0.5) / 2), floor((v + 0.5) / 2).
    EXPECT_EQ(pixel[0], 15 * 45 + 22);
    EXPECT_EQ(pixel[1], -1);
    EXPECT_EQ(pixel[2], 15 * 45 + 5);
    EXPECT_EQ(pixel[3], 15 * 45 + 5);
    EXPECT_EQ(pixel[4], -1);
    EXPECT_EQ(pixel[5], -1);
    EXPECT_EQ(pixel[6], -1);
    EXPECT_EQ(pixel[7], -1);

    // The same points seen from a camera moved 1 m along +x: camera_to_scene maps the camera's
    // axes into the scene, so the scene's points are shifted by -1 m in the camera frame.
    Eigen::Matrix4d moved = Eigen::Matrix4d::Identity();
    moved(0, 3) = 1.0;
    core::Points3f q = p;
    for (int i = 0; i < q.rows(); ++i) q(i, 0) += 1.0f;
    std::vector<int32_t> again;
    FramePixels(q, moved, depth, k, o, &again);
    EXPECT_EQ(again, pixel);

    // A hole in the depth (0) keeps nothing there.
    recon::DepthImage holed = depth;
    std::fill(holed.depth.begin(), holed.depth.end(), 0.0f);
    FramePixels(p, Eigen::Matrix4d::Identity(), holed, k, o, &pixel);
    EXPECT_EQ(std::count(pixel.begin(), pixel.end(), -1), 8);
}

TEST(LabelFusion, VotesPerClassAndCountsFramesWithALabel) {
    LabelFusion f(3, 4);
    const std::vector<int32_t> pixel = {0, 1, -1};
    const uint16_t a[2] = {2, 65535};
    const uint16_t b[2] = {2, 3};
    const uint16_t c[2] = {1, 3};
    f.Add(pixel, a);
    f.Add(pixel, b);
    f.Add(pixel, c);
    EXPECT_EQ(f.views(), (std::vector<int32_t>{3, 2, 0}));
    EXPECT_EQ(f.votes(), (std::vector<int32_t>{0, 1, 2, 0, 0, 0, 0, 2, 0, 0, 0, 0}));
}

TEST(FeatureFusion, MeanFeatureAndTheFramesAgreement) {
    core::MatrixXfR t = core::MatrixXfR::Identity(3, 3);  // class c = axis c
    FeatureFusion f(2, t);
    const std::vector<int32_t> pixel = {0, -1};
    const float frame1[3] = {1.0f, 0.0f, 0.0f};
    const float frame2[3] = {1.0f, 0.2f, 0.0f};
    const float frame3[3] = {0.0f, 0.9f, 0.0f};  // disagrees
    f.Add(pixel, frame1, 1);
    f.Add(pixel, frame2, 1);
    f.Add(pixel, frame3, 1);
    const core::TtaResult r = f.Finish(10.0);
    EXPECT_EQ(f.views(), (std::vector<int32_t>{3, 0}));
    EXPECT_NEAR(r.mean_embedding(0, 0), 2.0f / 3.0f, 1e-6);
    EXPECT_NEAR(r.mean_embedding(0, 1), 1.1f / 3.0f, 1e-6);
    Eigen::Index best = 0;
    const float top = r.unary.row(0).maxCoeff(&best);
    EXPECT_EQ(best, 0);
    EXPECT_NEAR(r.view_agreement[0], 2.0f / 3.0f, 1e-6);
    EXPECT_NEAR(r.reliability[0], 2.0f / 3.0f * top, 1e-6);
    EXPECT_EQ(r.reliability[1], 0.0f);  // unseen
    EXPECT_NEAR(r.unary(1, 0), 1.0f / 3.0f, 1e-6);
}

// --- A SynthRooms room's own scan --------------------------------------------------------------

constexpr int kFrames = 300;
constexpr int kMapW = 160, kMapH = 120;  // the 2D maps, half the depth's 320x240

struct Room {
    fs::path root, scene_dir;
    std::string scene;  ///< SCENE_gt.ply
    core::Scene mesh;
    eval::LabelSet set;  ///< scannet40: NYU40 ids 1..40
    std::vector<Eigen::Matrix4d> poses;
    recon::Intrinsics depth_k;
};

const Room& TheRoom() {
    static const Room room = [] {
        Room r;
        r.root = fs::temp_directory_path() / ("utto-fuse2d-" + std::to_string(::getpid()));
        fs::remove_all(r.root);
        SynthConfig sc;
        sc.out_dir = (r.root / "data").string();
        sc.first_seed = 1;
        sc.trajectory.frames = kFrames;
        sc.camera = render::PinholeIntrinsics{}.Resized(320, 240);
        RunSynth(sc);
        r.scene_dir = r.root / "data" / "synth_000001";
        r.scene = (r.scene_dir / "synth_000001_gt.ply").string();
        r.mesh = io::ReadPly(r.scene);
        r.set = ResolveSegmentClasses("scannet40");
        const recon::io::DepthSequence seq(r.scene_dir.string(), recon::io::DepthFormat::kAuto, {});
        r.depth_k = seq.intrinsics();
        for (const auto& p : recon::io::ReadGroundTruth(seq)) r.poses.push_back(p.value());
        return r;
    }();
    return room;
}

class Fuse2dRoom : public ::testing::Test {
  protected:
    static void TearDownTestSuite() { fs::remove_all(TheRoom().root); }
};

using utto::testing::AsPinhole;

/// Label maps of the room's ground truth along its own scan (scannet40 class indices), each with
/// `corrupt` of its pixels replaced by a random class.
void WriteLabelMaps(const Room& r, const fs::path& dir, double corrupt, uint32_t seed) {
    utto::testing::WriteLabelMaps(r.mesh, r.poses, r.depth_k, kMapW, kMapH, r.set, dir, corrupt,
                                  seed);
}

/// Per reference vertex, whether some frame sees its surface where fusion samples it (halfway to
/// its faces' centroid): the vertex's face turned towards the camera (the mesh is flat-shaded: a
/// vertex carries its face's normal), inside the maps' 10-pixel border, within 2 cm + 1% of the
/// ideal rendering's depth at its pixel (from the mesh), and with a depth in the frame itself (the
/// sensor's dropouts see nothing).
std::vector<bool> SeenByTheScan(const Room& r) {
    const render::DepthRenderer renderer(r.mesh);
    const render::PinholeIntrinsics k = AsPinhole(r.depth_k);
    const recon::io::DepthSequence seq(r.scene_dir.string(), recon::io::DepthFormat::kAuto, {});
    const int64_t n = r.mesh.NumVertices();
    const core::Points3f samples = SamplePoints(r.mesh, 0.5);
    std::vector<bool> seen(static_cast<size_t>(n), false);
    for (int f = 0; f < kFrames; ++f) {
        const Eigen::Matrix4d& pose = r.poses[static_cast<size_t>(f)];
        const render::DepthFrame frame = renderer.Render(Eigen::Isometry3d(pose), k);
        const recon::DepthImage measured = seq.LoadDepth(static_cast<size_t>(f));
        const Eigen::Matrix4d inv = pose.inverse();
        const Eigen::Vector3d centre = pose.topRightCorner<3, 1>();
        for (int64_t v = 0; v < n; ++v) {
            const Eigen::Vector3d world = samples.row(v).cast<double>().transpose();
            if (r.mesh.normals.row(v).cast<double>().dot(centre - world) <= 0.0) continue;
            const Eigen::Vector4d p = inv * world.homogeneous();
            if (p.z() <= 0.05) continue;
            const double u = k.fx * p.x() / p.z() + k.cx, w = k.fy * p.y() / p.z() + k.cy;
            const double mu = std::floor((u + 0.5) * kMapW / k.width);
            const double mv = std::floor((w + 0.5) * kMapH / k.height);
            if (mu < 10 || mu >= kMapW - 10 || mv < 10 || mv >= kMapH - 10) continue;
            const auto x = static_cast<int>(std::lround(u)), y = static_cast<int>(std::lround(w));
            if (x < 0 || x >= k.width || y < 0 || y >= k.height) continue;
            const float d = frame.depth[static_cast<size_t>(y * k.width + x)];
            const float m = measured.At(x, y);
            if (d > 0 && std::abs(p.z() - d) <= 0.02 + 0.01 * p.z() && m > 0 &&
                std::abs(p.z() - m) <= 0.25 * m)
                seen[static_cast<size_t>(v)] = true;
        }
    }
    return seen;
}

Fuse2dConfig LabelConfig(const Room& r, const fs::path& maps, const std::string& out) {
    Fuse2dConfig c;
    c.scene = r.scene;
    c.frames = r.scene_dir.string();
    c.pixel_labels = (maps / "{n}.png").string();
    c.classes = "scannet40";
    c.out_dir = out;
    return c;
}

struct Scored {
    double seen_correct = 0.0;  ///< share of the scan-seen vertices with their true label
    int64_t seen = 0;
};

Scored Score(const Room& r, const std::string& labels_ply, const std::vector<bool>& seen) {
    const core::Scene out = io::ReadPly(labels_ply);
    const auto& pred = out.scalars.at("label");
    const auto& truth = r.mesh.scalars.at("label");
    Scored s;
    int64_t correct = 0;
    for (size_t v = 0; v < seen.size(); ++v) {
        if (!seen[v] || truth[v] <= 0) continue;
        ++s.seen;
        correct += pred[v] == truth[v] ? 1 : 0;
    }
    s.seen_correct = static_cast<double>(correct) / static_cast<double>(s.seen);
    return s;
}

TEST_F(Fuse2dRoom, GroundTruthMapsGiveTheTrueLabelsAndLeaveTheUnseenUnlabelled) {
    const Room& r = TheRoom();
    utto::testing::TempDir dir;
    WriteLabelMaps(r, dir.path() / "maps", 0.0, 1);
    const Fuse2dReport rep = RunFuse2d(LabelConfig(r, dir.path() / "maps", dir.File("out")));
    EXPECT_EQ(rep.frames_used, kFrames);
    const std::vector<bool> seen = SeenByTheScan(r);
    const Scored s = Score(r, dir.File("out/labels.ply"), seen);
    ASSERT_GT(s.seen, r.mesh.NumVertices() / 10);
    EXPECT_GE(s.seen_correct, 0.95) << s.seen << " vertices seen";

    // Unseen: label -1 exactly where no frame kept the vertex, and never where the scan saw it.
    const core::Scene out = io::ReadPly(dir.File("out/labels.ply"));
    const auto& label = out.scalars.at("label");
    const auto& views = out.scalars.at("views");
    std::vector<int64_t> shape;
    const std::vector<int64_t> views_npy = io::ReadNpyAsInt(dir.File("out/views.npy"), &shape);
    int64_t unseen = 0;
    for (size_t v = 0; v < label.size(); ++v) {
        ASSERT_EQ(label[v] == -1, views[v] == 0) << "vertex " << v;
        ASSERT_EQ(views_npy[v], static_cast<int64_t>(views[v]));
        unseen += label[v] == -1 ? 1 : 0;
        if (seen[v]) {
            EXPECT_NE(label[v], -1) << "vertex " << v << " was seen";
        }
    }
    EXPECT_GT(unseen, 0);
    const nlohmann::json run = io::ReadJson(dir.File("out/run.json"));
    EXPECT_EQ(run["views"]["unseen"].get<int64_t>(), unseen);
    EXPECT_EQ(run["poses"]["source"], "dataset");
    EXPECT_FALSE(fs::exists(dir.File("out/probs.npy")));  // labels only: no probabilities

    // Occlusion: a vertex that lies, in every frame whose maps it falls in, more than twice the
    // tolerance behind the surface the ideal rendering shows, takes no label from that surface.
    const render::DepthRenderer renderer(r.mesh);
    const render::PinholeIntrinsics k = AsPinhole(r.depth_k);
    const core::Points3f samples = SamplePoints(r.mesh, 0.5);
    std::vector<int> hidden(label.size(), -1);  // -1 never inside, 1 always hidden, 0 not
    for (int f = 0; f < kFrames; ++f) {
        const Eigen::Matrix4d& pose = r.poses[static_cast<size_t>(f)];
        const render::DepthFrame frame = renderer.Render(Eigen::Isometry3d(pose), k);
        const Eigen::Matrix4d inv = pose.inverse();
        for (size_t v = 0; v < label.size(); ++v) {
            const Eigen::Vector4d p =
                inv *
                samples.row(static_cast<Eigen::Index>(v)).cast<double>().transpose().homogeneous();
            if (p.z() <= 0.05) continue;
            const double u = k.fx * p.x() / p.z() + k.cx, w = k.fy * p.y() / p.z() + k.cy;
            const auto x = static_cast<int>(std::lround(u)), y = static_cast<int>(std::lround(w));
            if (x < 0 || x >= k.width || y < 0 || y >= k.height) continue;
            const float d = frame.depth[static_cast<size_t>(y * k.width + x)];
            const bool behind = d > 0 && p.z() > d * (1.0 + 2.0 * 0.25);
            hidden[v] = (hidden[v] != 0 && behind) ? 1 : 0;
        }
    }
    int64_t always_hidden = 0;
    for (size_t v = 0; v < label.size(); ++v) {
        if (hidden[v] != 1) continue;
        ++always_hidden;
        EXPECT_EQ(label[v], -1) << "vertex " << v << " is hidden in every frame";
    }
    EXPECT_GT(always_hidden, 0);
}

TEST_F(Fuse2dRoom, MapsWrongInThirtyPercentOfTheirPixelsStillFuseToTheTrueLabels) {
    const Room& r = TheRoom();
    utto::testing::TempDir dir;
    WriteLabelMaps(r, dir.path() / "maps", 0.3, 7);
    RunFuse2d(LabelConfig(r, dir.path() / "maps", dir.File("out")));
    const Scored s = Score(r, dir.File("out/labels.ply"), SeenByTheScan(r));
    EXPECT_GE(s.seen_correct, 0.90) << s.seen << " vertices seen";
}

TEST_F(Fuse2dRoom, PosesFromTheRoomsOwnReconstructionScoreAsTheDatasetsDo) {
    const Room& r = TheRoom();
    utto::testing::TempDir dir;
    WriteLabelMaps(r, dir.path() / "maps", 0.0, 1);
    ReconstructConfig rc;
    rc.input = r.scene_dir.string();
    rc.out = dir.File("recon");
    rc.evaluate_ground_truth = true;  // the alignment eval uses to score the map
    RunReconstruct(rc);
    const std::string mesh = dir.File("recon/mesh.ply");
    // The reconstruction's own trajectory, and the dataset's poses mapped into the map's frame by
    // its run.json.
    Fuse2dConfig own = LabelConfig(r, dir.path() / "maps", dir.File("own"));
    own.scene = mesh;
    own.trajectory = dir.File("recon/trajectory.txt");
    RunFuse2d(own);
    Fuse2dConfig dataset = LabelConfig(r, dir.path() / "maps", dir.File("dataset"));
    dataset.scene = mesh;
    RunFuse2d(dataset);
    EXPECT_EQ(io::ReadJson(dir.File("own/run.json"))["poses"]["source"], "trajectory");
    EXPECT_TRUE(io::ReadJson(dir.File("dataset/run.json"))["poses"].contains("mapped_by"));
    EvalOptions eo;
    eo.label_set = "scannet20";
    eo.convention = "openscene";
    eo.run_record = dir.File("recon/run.json");
    const std::string reference = (r.scene_dir / "synth_000001_scanned.ply").string();
    const EvalResult a = RunEval(dir.File("own/labels.ply"), reference, eo, dir.File("own.json"));
    const EvalResult b =
        RunEval(dir.File("dataset/labels.ply"), reference, eo, dir.File("dataset.json"));
    // The map's own poses are consistent with its small drift, the dataset's are not: the own
    // trajectory may score higher, and must not score more than 2 points lower.
    EXPECT_GE(b.metrics.mean_iou, 0.6);
    EXPECT_GE(a.metrics.mean_iou, b.metrics.mean_iou - 0.02);
    EXPECT_GE(a.metrics.mean_accuracy, b.metrics.mean_accuracy - 0.02);
    EXPECT_NEAR(a.metrics.overall_accuracy, b.metrics.overall_accuracy, 0.02);
}

TEST_F(Fuse2dRoom, RunScoresTheFusionOfEachScenesOwnMaps) {
    const Room& r = TheRoom();
    utto::testing::TempDir dir;
    WriteLabelMaps(r, dir.path() / "inputs" / "synth_000001", 0.0, 1);
    {
        std::ofstream split(dir.File("val.txt"));
        split << "synth_000001\n";
    }
    RunOptions o;
    o.data.dataset = "synthrooms";
    o.data.root = (r.root / "data").string();
    o.data.split_file = dir.File("val.txt");
    o.methods = {"fuse2d"};
    o.label_sets = {"scannet40"};
    o.out = dir.File("results");
    SegmentModelSpecs models;
    models.fuse2d_inputs = dir.File("inputs");
    const RunSummary sum = RunSplit(o, BuiltinMethods(models));
    ASSERT_EQ(sum.failed, 0) << (sum.failures.empty() ? "" : sum.failures.front());
    EXPECT_EQ(sum.done, 1);
    // The run's score is that of the fused labels against the reference, unseen vertices missed.
    const std::string job = o.out + "/fuse2d/scannet40/synth_000001";
    const nlohmann::json m = io::ReadJson(job + "/metrics.json");
    const EvalResult direct = RunEval(
        job + "/labels.ply", r.scene,
        [] {
            EvalOptions e;
            e.label_set = "scannet40";
            return e;
        }(),
        dir.File("direct.json"));
    EXPECT_NEAR(m["miou"].get<double>(), direct.metrics.mean_iou, 1e-12);
    EXPECT_GT(direct.metrics.missed, 0);  // what the scan never saw
    // Without inputs the method says what it needs.
    o.out = dir.File("results2");
    const RunSummary none = RunSplit(o, BuiltinMethods({}));
    ASSERT_EQ(none.failed, 1);
    EXPECT_NE(none.failures.front().find("--fuse2d-inputs"), std::string::npos);
}

// --- Feature maps and UTTO on top --------------------------------------------------------------

TEST_F(Fuse2dRoom, FeatureMapsFuseToTheirClassesAndUttoRefinesThem) {
    const Room& r = TheRoom();
    utto::testing::TempDir dir;
    // The text encoder: a table of one-hot class embeddings (d = C), and per pixel the one-hot
    // embedding of the ground truth's class plus a small constant.
    const int c = r.set.NumClasses();
    core::MatrixXfR table = core::MatrixXfR::Identity(c, c);
    io::WriteNpy(dir.File("text.npy"), table);
    {
        std::ofstream names(dir.File("names.txt"));
        for (const auto& name : r.set.names) names << name << "\n";
    }
    WriteLabelMaps(r, dir.path() / "maps", 0.0, 1);
    fs::create_directories(dir.path() / "features");
    for (int f = 0; f < kFrames; f += 4) {
        const recon::io::Image16 img =
            recon::io::ReadPng16((dir.path() / "maps" / (std::to_string(f) + ".png")).string());
        std::vector<float> map(static_cast<size_t>(kMapW * kMapH * c), 0.01f);
        for (size_t i = 0; i < img.pixels.size(); ++i)
            if (img.pixels[i] != 65535) map[i * static_cast<size_t>(c) + img.pixels[i]] = 1.0f;
        io::WriteNpy(dir.File("features/" + std::to_string(f) + ".npy"), map.data(),
                     {kMapH, kMapW, c});
    }
    Fuse2dConfig cfg;
    cfg.scene = r.scene;
    cfg.frames = r.scene_dir.string();
    cfg.pixel_features = dir.File("features/{n}.npy");
    cfg.classes = "scannet40";
    cfg.text_encoder = "table:" + dir.File("text.npy") + "," + dir.File("names.txt");
    cfg.templates = "single";
    cfg.every = 4;
    cfg.out_dir = dir.File("plain");
    const Fuse2dReport plain = RunFuse2d(cfg);
    EXPECT_EQ(plain.frames_used, kFrames / 4);
    const std::vector<bool> seen = SeenByTheScan(r);
    // Only every fourth frame fused: score the vertices those frames kept.
    const core::Scene out = io::ReadPly(dir.File("plain/labels.ply"));
    const auto& views = out.scalars.at("views");
    std::vector<bool> kept(seen.size());
    for (size_t v = 0; v < seen.size(); ++v) kept[v] = seen[v] && views[v] > 0;
    EXPECT_GE(Score(r, dir.File("plain/labels.ply"), kept).seen_correct, 0.95);
    std::vector<int64_t> shape;
    const std::vector<float> probs = io::ReadNpyAsFloat(dir.File("plain/probs.npy"), &shape);
    EXPECT_EQ(shape, (std::vector<int64_t>{r.mesh.NumVertices(), c}));

    cfg.utto = true;
    cfg.out_dir = dir.File("utto");
    RunFuse2d(cfg);
    const nlohmann::json run = io::ReadJson(dir.File("utto/run.json"));
    EXPECT_GT(run["solver"]["iterations"].get<int>(), 0);
    EXPECT_LT(run["solver"]["simplex_deviation"].get<double>(), 1e-3);
    EXPECT_GE(Score(r, dir.File("utto/labels.ply"), kept).seen_correct, 0.95);
    const core::Scene refined = io::ReadPly(dir.File("utto/labels.ply"));
    EXPECT_EQ(refined.scalars.at("views"), views);  // unseen stays unseen
}

// --- Bad input ---------------------------------------------------------------------------------

TEST_F(Fuse2dRoom, BadInputIsAClearErrorAndWritesNothing) {
    const Room& r = TheRoom();
    utto::testing::TempDir dir;
    WriteLabelMaps(r, dir.path() / "maps", 0.0, 1);
    auto expect_error = [&](Fuse2dConfig c, const std::string& needle) {
        c.out_dir = dir.File("out");
        try {
            RunFuse2d(c);
            ADD_FAILURE() << "no error; expected one naming " << needle;
        } catch (const core::Error& e) {
            EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
        }
        EXPECT_FALSE(fs::exists(dir.File("out")));
    };
    // A frame with no 2D file.
    fs::copy(dir.path() / "maps", dir.path() / "holed");
    fs::remove(dir.path() / "holed" / "17.png");
    expect_error(LabelConfig(r, dir.path() / "holed", ""), "17.png");
    // Labels beyond the class list.
    Fuse2dConfig few = LabelConfig(r, dir.path() / "maps", "");
    few.classes = "wall,floor";
    expect_error(few, "beyond the 2 classes");
    // A label map of another size than the first.
    fs::copy(dir.path() / "maps", dir.path() / "sized");
    recon::io::Image16 small;
    small.width = 80;
    small.height = 60;
    small.pixels.assign(80 * 60, 0);
    recon::io::WritePng16((dir.path() / "sized" / "5.png").string(), small);
    expect_error(LabelConfig(r, dir.path() / "sized", ""), "expected 160x120");
    // Features of the wrong dimension.
    fs::create_directories(dir.path() / "features");
    for (int f = 0; f < kFrames; ++f) {
        std::vector<float> map(static_cast<size_t>(kMapW * kMapH * 3), 0.0f);
        io::WriteNpy(dir.File("features/" + std::to_string(f) + ".npy"), map.data(),
                     {kMapH, kMapW, 3});
    }
    Fuse2dConfig feat = LabelConfig(r, dir.path() / "maps", "");
    feat.pixel_labels.clear();
    feat.pixel_features = dir.File("features/{n}.npy");
    expect_error(feat, "d of the text encoder");
    // Both inputs, or a pattern without {n}.
    Fuse2dConfig both = LabelConfig(r, dir.path() / "maps", "");
    both.pixel_features = feat.pixel_features;
    expect_error(both, "exactly one");
    Fuse2dConfig fixed = LabelConfig(r, dir.path() / "maps", "");
    fixed.pixel_labels = dir.File("maps/0.png");
    expect_error(fixed, "{n}");
}

}  // namespace
}  // namespace utto::pipelines

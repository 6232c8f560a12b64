// utto reconstruct end to end: real TUM data (ATE), a rendered analytic room written as a ScanNet
// folder and as .sens (geometry against the analytic surface; colour bytes cannot matter), and
// corrupt inputs (clear error, nothing written).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "../common/data_dir.hpp"
#include "../common/synthetic_depth.hpp"
#include "../common/temp_dir.hpp"
#include "utto/core/error.hpp"
#include "utto/io/ply.hpp"
#include "utto/io/provenance.hpp"
#include "utto/pipelines/eval_recon.hpp"
#include "utto/pipelines/evaluate.hpp"
#include "utto/pipelines/reconstruct.hpp"
#include "utto/pipelines/segment.hpp"
#include "utto/recon/io/png16.hpp"
#include "utto/recon/io/sens_file.hpp"

namespace fs = std::filesystem;
using namespace utto;
using utto::testing::ReadBytes;

namespace {

constexpr int kFrames = 40;

std::vector<uint16_t> ToMillimetres(const recon::DepthImage& d) {
    std::vector<uint16_t> raw(d.depth.size());
    for (size_t i = 0; i < raw.size(); ++i)
        raw[i] = static_cast<uint16_t>(std::lround(d.depth[i] * 1000.0f));
    return raw;
}

void WriteSyntheticScanNet(const fs::path& dir, const recon::Intrinsics& k, int frames) {
    utto::testing::AnalyticRoom room;
    fs::create_directories(dir / "depth");
    fs::create_directories(dir / "pose");
    fs::create_directories(dir / "intrinsic");
    std::ofstream(dir / "intrinsic" / "intrinsic_depth.txt")
        << k.fx << " 0 " << k.cx << " 0\n0 " << k.fy << " " << k.cy << " 0\n0 0 1 0\n0 0 0 1\n";
    for (int i = 0; i < frames; ++i) {
        const Eigen::Isometry3d pose = utto::testing::OrbitPose(i, frames);
        const recon::DepthImage d =
            utto::testing::RenderDepth(room, k, pose, 0.002, static_cast<uint64_t>(i));
        recon::io::WritePng16((dir / "depth" / (std::to_string(i) + ".png")).string(),
                              {k.width, k.height, ToMillimetres(d)});
        std::ofstream out(dir / "pose" / (std::to_string(i) + ".txt"));
        out.precision(12);
        out << pose.matrix() << "\n";
    }
}

void WriteSyntheticSens(const std::string& path, const recon::Intrinsics& k, int frames,
                        uint64_t colour_seed) {
    utto::testing::AnalyticRoom room;
    recon::io::SensHeader h;
    h.depth_width = static_cast<uint32_t>(k.width);
    h.depth_height = static_cast<uint32_t>(k.height);
    h.intrinsic_depth(0, 0) = static_cast<float>(k.fx);
    h.intrinsic_depth(1, 1) = static_cast<float>(k.fy);
    h.intrinsic_depth(0, 2) = static_cast<float>(k.cx);
    h.intrinsic_depth(1, 2) = static_cast<float>(k.cy);
    std::mt19937_64 rng(colour_seed);
    std::vector<recon::io::SensFrameData> data(static_cast<size_t>(frames));
    for (int i = 0; i < frames; ++i) {
        const Eigen::Isometry3d pose = utto::testing::OrbitPose(i, frames);
        data[i].depth = ToMillimetres(
            utto::testing::RenderDepth(room, k, pose, 0.002, static_cast<uint64_t>(i)));
        data[i].camera_to_world = pose.matrix().cast<float>();
        data[i].color_payload.resize(3000 + 17 * static_cast<size_t>(i));
        for (auto& c : data[i].color_payload) c = static_cast<char>(rng());
    }
    recon::io::WriteSens(path, h, data);
}

// run.json's world_frame.world_from_tracking: the tracking frame (the first camera's) into the
// frame of mesh.ply and trajectory.txt.
Eigen::Isometry3d WorldFromTracking(const std::string& run_json) {
    const auto m = io::ReadJson(run_json)["world_frame"]["world_from_tracking"];
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 4; ++c) t.matrix()(r, c) = m[r][c].get<double>();
    return t;
}

pipelines::ReconstructConfig Config(const std::string& in, const std::string& out) {
    pipelines::ReconstructConfig c;
    c.input = in;
    c.out = out;
    c.evaluate_ground_truth = true;
    return c;
}

// The 20-frame analytic-room scan at 160 px, reconstructed without fragments into TMP/out (ATE
// under 1.5 cm: under 1 cm in the host build, 1.22 cm in the portable one, -DUTTO_HOST_ARCH=OFF);
// returns mesh.ply's true placement in the room (the first pose after the run's world frame).
Eigen::Isometry3d ReconstructSmallRoom(const utto::testing::TempDir& tmp, double voxel) {
    WriteSyntheticScanNet(tmp.path() / "scene", utto::testing::KinectLike(160), 20);
    auto cfg = Config((tmp.path() / "scene").string(), tmp.File("out"));
    cfg.reconstruction.tracker.tsdf.voxel_size = voxel;
    cfg.reconstruction.use_fragments = false;
    EXPECT_LT(pipelines::RunReconstruct(cfg).ate_rmse, 0.015);
    return utto::testing::OrbitPose(0, 20) * WorldFromTracking(tmp.File("out/run.json")).inverse();
}

}  // namespace

TEST(Reconstruct, TumFr1XyzAteWithinOnePointFiveCentimetres) {
    UTTO_REQUIRE_DATA("tum_fr1_xyz");
    utto::testing::TempDir tmp;
    const auto out = tmp.File("out");
    const auto s =
        pipelines::RunReconstruct(Config(utto::testing::DataDir() + "/tum_fr1_xyz", out));
    EXPECT_EQ(s.frames, 37);
    EXPECT_EQ(s.frames_dropped, 0);
    ASSERT_TRUE(s.has_ate);
    EXPECT_LE(s.ate_rmse, 0.015);
    const auto run = io::ReadJson(out + "/run.json");
    EXPECT_LE(run["ground_truth"]["ate_rmse_m"].get<double>(), 0.015);
    EXPECT_EQ(run["setting"], "private");
    std::ifstream traj(out + "/trajectory.txt");
    std::string line, first;
    int lines = 0;
    while (std::getline(traj, line)) first = lines++ == 0 ? line : first;
    EXPECT_EQ(lines, 37);
    EXPECT_EQ(first.rfind("1305031102.160407 ", 0), 0u);
    const std::string ply = ReadBytes(out + "/mesh.ply");
    EXPECT_EQ(ply.substr(0, ply.find("end_header")).find("red"), std::string::npos);  // no colour
    EXPECT_GT(io::ReadPly(out + "/mesh.ply").faces.rows(), 10000);
}

TEST(Reconstruct, AnalyticRoomScanNetFolderTrajectoryAndGeometry) {
    utto::testing::TempDir tmp;
    const recon::Intrinsics k = utto::testing::KinectLike(320);
    WriteSyntheticScanNet(tmp.path() / "scene", k, kFrames);
    auto cfg = Config((tmp.path() / "scene").string(), tmp.File("out"));
    cfg.reconstruction.tracker.tsdf.voxel_size = 0.02;
    cfg.reconstruction.fragments.frames_per_fragment =
        15;  // 3 fragments: exercises registration + pose graph
    const auto s = pipelines::RunReconstruct(cfg);
    EXPECT_EQ(s.frames_dropped, 0);
    EXPECT_EQ(s.fragments, 3);
    ASSERT_TRUE(s.has_ate);
    EXPECT_LT(s.ate_rmse, 0.01);
    // The mesh is in the gravity frame found from its own geometry: the analytic room's world
    // (Z up, floor at z = 0, walls along X and Y) turned about Z by a multiple of 90 degrees and
    // shifted so that the first camera is at x = y = 0.
    const core::Scene mesh = io::ReadPly(tmp.File("out") + "/mesh.ply");
    const Eigen::Isometry3d first = utto::testing::OrbitPose(0, kFrames);
    const auto run = io::ReadJson(tmp.File("out/run.json"));
    EXPECT_TRUE(run["world_frame"]["up_from_surfaces"].get<bool>());
    EXPECT_TRUE(run["world_frame"]["floor_found"].get<bool>());
    EXPECT_TRUE(run["world_frame"]["yaw_from_walls"].get<bool>());
    const Eigen::Isometry3d world_from_mesh =
        first * WorldFromTracking(tmp.File("out/run.json")).inverse();
    const Eigen::Matrix3d r = world_from_mesh.linear();
    EXPECT_LT(std::acos(std::min(1.0, r(2, 2))), 0.5 * M_PI / 180.0) << r;  // up
    const double turn = std::atan2(r(1, 0), r(0, 0)) / (M_PI / 2);
    EXPECT_LT(std::abs(turn - std::round(turn)) * 90.0, 0.5) << r;  // walls along X and Y
    EXPECT_LT(std::abs(world_from_mesh.translation().z()), 0.01);   // the floor at z = 0
    EXPECT_LT((world_from_mesh.inverse() * first.translation()).head<2>().norm(), 1e-6);
    utto::testing::AnalyticRoom room;
    std::vector<double> d;
    for (Eigen::Index i = 0; i < mesh.positions.rows(); ++i)
        d.push_back(
            room.Distance(world_from_mesh * mesh.positions.row(i).transpose().cast<double>()));
    ASSERT_GT(d.size(), 1000u);
    std::sort(d.begin(), d.end());
    EXPECT_LT(d[d.size() / 2], 0.005);
    EXPECT_LT(d[d.size() * 95 / 100], 0.02);
}

// mesh.ply is in the run's own (gravity) frame. `utto eval-recon --mesh OUT/mesh.ply --ref REF.ply`
// maps it into the reference frame by the run's ground-truth alignment; the oracle reference is
// mesh.ply moved back into the first camera's frame and from there by the true first pose.
TEST(Reconstruct, EvalReconMapsTheRunsMeshIntoTheReferenceFrame) {
    utto::testing::TempDir tmp;
    const recon::Intrinsics k = utto::testing::KinectLike(160);
    WriteSyntheticScanNet(tmp.path() / "scene", k, 20);
    auto cfg = Config((tmp.path() / "scene").string(), tmp.File("out"));
    cfg.reconstruction.tracker.tsdf.voxel_size = 0.02;
    cfg.reconstruction.use_fragments = false;
    ASSERT_LT(pipelines::RunReconstruct(cfg).ate_rmse, 0.01);
    core::Scene ref = io::ReadPly(tmp.File("out/mesh.ply"));
    const Eigen::Isometry3d first =
        utto::testing::OrbitPose(0, 20) * WorldFromTracking(tmp.File("out/run.json")).inverse();
    ASSERT_GT((first.matrix() - Eigen::Matrix4d::Identity()).norm(), 0.5);  // the frames differ
    for (Eigen::Index i = 0; i < ref.positions.rows(); ++i)
        ref.positions.row(i) =
            (first * ref.positions.row(i).transpose().cast<double>()).cast<float>().transpose();
    io::WritePly(tmp.File("ref.ply"), ref);
    pipelines::EvalReconConfig e;
    e.mesh = tmp.File("out/mesh.ply");
    e.reference = tmp.File("ref.ply");
    e.out_json = tmp.File("eval.json");
    e.metrics.sample_spacing = 0.02;
    const auto aligned = pipelines::RunEvalRecon(e);
    EXPECT_TRUE(aligned.alignment.applied);
    // The trajectory alignment is the true first pose up to the first frame's own error.
    const Eigen::Isometry3d diff = first.inverse() * aligned.alignment.transform;
    EXPECT_LT(diff.translation().norm(), 0.03);
    EXPECT_LT(Eigen::AngleAxisd(diff.linear()).angle(), 1.5 * M_PI / 180.0);
    EXPECT_GT(aligned.metrics.scores[2].fscore, 0.95);  // @5 cm
    EXPECT_TRUE(io::ReadJson(tmp.File("eval.json"))["alignment"]["applied"].get<bool>());
    e.align = "none";
    e.out_json.clear();
    const auto as_written = pipelines::RunEvalRecon(e);
    EXPECT_FALSE(as_written.alignment.applied);
    EXPECT_LT(as_written.metrics.scores[2].fscore, 0.5);
    // mesh_gt_frame.ply is already in the reference frame: auto leaves it, run refuses it.
    e.align = "auto";
    e.mesh = tmp.File("out/mesh_gt_frame.ply");
    const auto gt_frame = pipelines::RunEvalRecon(e);
    EXPECT_FALSE(gt_frame.alignment.applied);
    EXPECT_NEAR(gt_frame.metrics.scores[2].fscore, aligned.metrics.scores[2].fscore, 1e-3);
    e.align = "run";
    EXPECT_THROW(pipelines::RunEvalRecon(e), core::FileError);
    // A record without an alignment (no --gt): auto compares as written, run names the field.
    cfg.out = tmp.File("out_nogt");
    cfg.evaluate_ground_truth = false;
    pipelines::RunReconstruct(cfg);
    e.mesh = tmp.File("out_nogt/mesh.ply");
    e.align = "auto";
    EXPECT_FALSE(pipelines::RunEvalRecon(e).alignment.applied);
    e.align = "run";
    try {
        pipelines::RunEvalRecon(e);
        ADD_FAILURE() << "no error without an alignment";
    } catch (const core::FileError& err) {
        EXPECT_NE(std::string(err.what()).find("ground_truth.alignment_matrix"), std::string::npos)
            << err.what();
    }
    // A malformed matrix is an error naming the record and the field, in either mode.
    auto doc = io::ReadJson(tmp.File("out/run.json"));
    doc["ground_truth"]["mesh_alignment_matrix"][0][0] = 2.0;
    io::WriteJson(tmp.File("out/run.json"), doc);
    e.mesh = tmp.File("out/mesh.ply");
    e.align = "auto";
    try {
        pipelines::RunEvalRecon(e);
        ADD_FAILURE() << "no error for a non-rigid alignment";
    } catch (const core::FileError& err) {
        EXPECT_NE(std::string(err.what()).find("run.json"), std::string::npos) << err.what();
        EXPECT_NE(std::string(err.what()).find("rigid"), std::string::npos) << err.what();
    }
}

// `utto eval` of a prediction made on a reconstruction: the labels sit on mesh.ply's vertices in
// the run's frame; the segment run.json beside them names that mesh.ply, whose run.json holds the
// ground-truth alignment. The oracle ground truth is the same vertices at their true world
// positions, labelled by height (floor below 5 cm, wall above), so a correct mapping scores ~1.
TEST(Reconstruct, EvalMapsAPredictionOnTheMeshIntoTheReferenceFrame) {
    utto::testing::TempDir tmp;
    const Eigen::Isometry3d world_from_mesh = ReconstructSmallRoom(tmp, 0.02);
    const core::Scene mesh = io::ReadPly(tmp.File("out/mesh.ply"));
    core::Scene pred, gt;
    pred.positions = gt.positions = mesh.positions;
    std::vector<double> labels;
    for (Eigen::Index i = 0; i < mesh.positions.rows(); ++i) {
        const Eigen::Vector3d w =
            world_from_mesh * mesh.positions.row(i).transpose().cast<double>();
        gt.positions.row(i) = w.cast<float>().transpose();
        labels.push_back(w.z() < 0.05 ? 2 : 1);  // floor, wall
    }
    pred.scalars["label"] = gt.scalars["label"] = labels;
    fs::create_directories(tmp.path() / "seg");
    io::WritePly(tmp.File("seg/labels.ply"), pred);
    io::WritePly(tmp.File("gt.ply"), gt);
    pipelines::EvalOptions o;
    // Without the segment record nothing says where the labels lie: compared as written.
    const auto as_written =
        pipelines::RunEval(tmp.File("seg/labels.ply"), tmp.File("gt.ply"), o, tmp.File("m0.json"));
    EXPECT_FALSE(as_written.alignment.applied);
    EXPECT_LT(as_written.metrics.mean_iou, 0.5);
    o.align = "run";
    try {
        pipelines::RunEval(tmp.File("seg/labels.ply"), tmp.File("gt.ply"), o, tmp.File("m1.json"));
        ADD_FAILURE() << "no error without the segment record";
    } catch (const core::FileError& err) {
        EXPECT_NE(std::string(err.what()).find("inputs.scene.path"), std::string::npos)
            << err.what();
    }
    EXPECT_FALSE(fs::exists(tmp.File("m1.json")));
    // With it (as `utto segment` writes it) the labels follow the run's alignment.
    io::WriteJson(
        tmp.File("seg/run.json"),
        {{"tool", "utto"}, {"inputs", {{"scene", io::DescribeInput(tmp.File("out/mesh.ply"))}}}});
    o.align = "auto";
    const auto mapped =
        pipelines::RunEval(tmp.File("seg/labels.ply"), tmp.File("gt.ply"), o, tmp.File("m2.json"));
    EXPECT_TRUE(mapped.alignment.applied);
    EXPECT_GT(mapped.metrics.mean_iou, 0.95);
    EXPECT_TRUE(io::ReadJson(tmp.File("m2.json"))["alignment"]["applied"].get<bool>());
    // Naming the reconstruct record does the same, for a file of any name or size in its frame.
    fs::remove(tmp.File("seg/run.json"));
    o.run_record = tmp.File("out/run.json");
    EXPECT_NEAR(
        pipelines::RunEval(tmp.File("seg/labels.ply"), tmp.File("gt.ply"), o, tmp.File("m3.json"))
            .metrics.mean_iou,
        mapped.metrics.mean_iou, 1e-12);
    o.align = "none";
    EXPECT_THROW(
        pipelines::RunEval(tmp.File("seg/labels.ply"), tmp.File("gt.ply"), o, tmp.File("m4.json")),
        core::ConfigError);
}

// The chain as a user types it: `utto segment` on the run's mesh.ply (its own frame), then `utto
// eval` against a reference in the dataset's frame. The segment record `utto segment` writes must
// lead eval to the run's alignment: with it every reference vertex finds a labelled vertex within
// the transfer's 5 cm; compared as written, most do not. (What the labels are is not the test.)
TEST(Reconstruct, SegmentThenEvalFindsTheRunsAlignment) {
    utto::testing::TempDir tmp;
    const Eigen::Isometry3d world_from_mesh = ReconstructSmallRoom(tmp, 0.03);
    pipelines::SegmentConfig seg;
    seg.scene = tmp.File("out/mesh.ply");
    seg.out_dir = tmp.File("seg");
    seg.image_encoder = "none";
    seg.tta.views = 2;
    pipelines::RunSegment(seg);
    // The reference: mesh.ply's vertices at their true positions, all labelled wall.
    core::Scene gt = io::ReadPly(tmp.File("out/mesh.ply"));
    for (Eigen::Index i = 0; i < gt.positions.rows(); ++i)
        gt.positions.row(i) = (world_from_mesh * gt.positions.row(i).transpose().cast<double>())
                                  .cast<float>()
                                  .transpose();
    gt.scalars["label"].assign(static_cast<size_t>(gt.NumVertices()), 1.0);
    io::WritePly(tmp.File("gt.ply"), gt);
    pipelines::EvalOptions o;
    o.align = "run";
    const auto mapped =
        pipelines::RunEval(tmp.File("seg/labels.ply"), tmp.File("gt.ply"), o, tmp.File("m.json"));
    EXPECT_TRUE(mapped.alignment.applied);
    EXPECT_EQ(mapped.transfer_mode, "nearest");
    EXPECT_LT(mapped.transfer.missed, mapped.transfer.queries / 100);
    o.align = "none";
    const auto as_written =
        pipelines::RunEval(tmp.File("seg/labels.ply"), tmp.File("gt.ply"), o, tmp.File("m0.json"));
    EXPECT_GT(as_written.transfer.missed, as_written.transfer.queries / 2);
}

// Real data: four frames of Replica office0 (1200x680), tracked from depth alone, then scored
// against the scene's reference mesh by `utto eval-recon` (mesh.ply mapped by run.json's
// alignment). Four frames see a small part of the office: precision is the test, not recall.
TEST(Reconstruct, ReplicaOffice0AgainstItsReferenceMesh) {
    UTTO_REQUIRE_DATA("3dmatch_replica/replica");
    utto::testing::TempDir tmp;
    const std::string data = utto::testing::DataDir() + "/3dmatch_replica/replica";
    const auto s = pipelines::RunReconstruct(Config(data + "/office0", tmp.File("out")));
    EXPECT_EQ(s.frames, 4);
    EXPECT_EQ(s.frames_dropped, 0);
    ASSERT_TRUE(s.has_ate);
    EXPECT_LT(s.ate_rmse, 0.01);
    pipelines::EvalReconConfig e;
    e.mesh = tmp.File("out/mesh.ply");
    e.reference = data + "/office0_mesh.ply";
    e.align = "run";
    e.metrics.sample_spacing = 0.01;
    const auto r = pipelines::RunEvalRecon(e);
    EXPECT_TRUE(r.alignment.applied);
    EXPECT_GT(r.metrics.scores[1].precision, 0.9);  // @2 cm
    EXPECT_LT(r.metrics.accuracy_median, 0.01);
    // The gravity frame, from four frames looking 39 degrees down at a corner: Replica's world is
    // Z up, so the alignment into it keeps Z (the histogram peak alone was 5 degrees off).
    const Eigen::Matrix3d up = r.alignment.transform.linear();
    EXPECT_LT(std::acos(std::min(1.0, up(2, 2))) * 180.0 / M_PI, 1.0) << up;
}

TEST(Reconstruct, SensColourPayloadDoesNotChangeAnyOutputByte) {
    utto::testing::TempDir tmp;
    const recon::Intrinsics k = utto::testing::KinectLike(160);
    WriteSyntheticSens(tmp.File("a.sens"), k, 20, 1);
    WriteSyntheticSens(tmp.File("b.sens"), k, 20, 2);
    ASSERT_NE(ReadBytes(tmp.File("a.sens")), ReadBytes(tmp.File("b.sens")));
    auto ca = Config(tmp.File("a.sens"), tmp.File("out_a")),
         cb = Config(tmp.File("b.sens"), tmp.File("out_b"));
    ca.reconstruction.tracker.tsdf.voxel_size = cb.reconstruction.tracker.tsdf.voxel_size = 0.02;
    const auto sa = pipelines::RunReconstruct(ca);
    const auto sb = pipelines::RunReconstruct(cb);
    EXPECT_LT(sa.ate_rmse, 0.02);
    EXPECT_DOUBLE_EQ(sa.ate_rmse, sb.ate_rmse);
    EXPECT_EQ(ReadBytes(tmp.File("out_a/mesh.ply")), ReadBytes(tmp.File("out_b/mesh.ply")));
    EXPECT_EQ(ReadBytes(tmp.File("out_a/trajectory.txt")),
              ReadBytes(tmp.File("out_b/trajectory.txt")));
    EXPECT_GT(ReadBytes(tmp.File("out_a/mesh.ply")).size(), 1000u);
}

TEST(Reconstruct, CorruptInputsGiveClearErrorsAndWriteNothing) {
    utto::testing::TempDir tmp;
    const recon::Intrinsics k = utto::testing::KinectLike(160);
    const auto expect_error = [&](const std::string& input, const std::string& needle) {
        const std::string out = tmp.File("out");
        try {
            pipelines::RunReconstruct(Config(input, out));
            ADD_FAILURE() << "no error for " << input;
        } catch (const utto::core::Error& e) {
            EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
        }
        EXPECT_FALSE(fs::exists(out)) << input;
        for (const auto& e : fs::directory_iterator(tmp.path()))
            EXPECT_EQ(e.path().filename().string().find("out"), std::string::npos) << e.path();
    };
    // Truncated .sens.
    WriteSyntheticSens(tmp.File("full.sens"), k, 6, 1);
    const std::string bytes = ReadBytes(tmp.File("full.sens"));
    utto::testing::WriteBytes(tmp.File("cut.sens"), bytes.substr(0, bytes.size() * 2 / 3));
    expect_error(tmp.File("cut.sens"), "truncated");
    // Missing depth file, wrong bit depth half-way through, missing intrinsics.
    WriteSyntheticScanNet(tmp.path() / "scene", k, 6);
    std::ofstream(tmp.path() / "scene" / "depth" / "3.png") << "not a png";
    expect_error((tmp.path() / "scene").string(), "3.png: depth image: not a PNG file");
    fs::remove(tmp.path() / "scene" / "depth" / "3.png");
    fs::remove(tmp.path() / "scene" / "depth" / "2.png");
    fs::create_directories(tmp.path() / "tum" / "depth");
    std::ofstream(tmp.path() / "tum" / "depth.txt") << "1.0 depth/1.0.png\n2.0 depth/2.0.png\n";
    fs::copy(tmp.path() / "scene" / "depth" / "0.png", tmp.path() / "tum" / "depth" / "1.0.png");
    expect_error((tmp.path() / "tum").string(), "2.0.png: depth image: missing file");
    fs::remove(tmp.path() / "scene" / "intrinsic" / "intrinsic_depth.txt");
    expect_error((tmp.path() / "scene").string(), "intrinsics: missing");
}

TEST(Reconstruct, WorldFrameIsValidated) {
    try {
        recon::ParseWorldFrame("z-up");
        ADD_FAILURE() << "no error for world_frame z-up";
    } catch (const core::ConfigError& e) {
        EXPECT_NE(std::string(e.what()).find("world_frame"), std::string::npos) << e.what();
    }
    EXPECT_EQ(recon::ParseWorldFrame("first-camera"), recon::WorldFrame::kFirstCamera);
    EXPECT_EQ(recon::ParseWorldFrame(recon::WorldFrameName(recon::WorldFrame::kGravity)),
              recon::WorldFrame::kGravity);
    auto cfg = Config("in", "out");
    cfg.reconstruction.world_frame = recon::WorldFrame::kFirstCamera;
    cfg.reconstruction.gravity.floor_share = 2.0;
    EXPECT_THROW(cfg.Validate(), core::ConfigError);
    cfg.reconstruction.gravity = {};
    EXPECT_NO_THROW(cfg.Validate());
}

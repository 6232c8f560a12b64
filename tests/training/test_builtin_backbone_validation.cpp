// The committed built-in backbone on SynthRooms VALIDATION seeds (0-9999, never used in
// training): per-point argmax over the ScanNet20 prototypes is far above chance and floor and
// walls are mostly right, on the whole room and on the part one scan sees; the result is
// deterministic. Also the training data's partial maps (RoomScanSamples) and their switch.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "utto/core/error.hpp"
#include "utto/eval/label_set.hpp"
#include "utto/models/backbone.hpp"
#include "utto/models/mlp.hpp"
#include "utto/models/prompt_templates.hpp"
#include "utto/models/text_encoder.hpp"
#include "utto/synth/scanned_surface.hpp"
#include "utto/synth/synth.hpp"
#include "utto/training/backbone_training_data.hpp"
#include "utto/training/train_backbone.hpp"

namespace utto::training {
namespace {

TEST(BuiltinBackboneValidation, FarAboveChanceOnValidationSeeds) {
    const auto bb = models::MakeBackbone("builtin");
    const core::MatrixXfR protos = BuiltinScanNet20Prototypes();
    ASSERT_EQ(protos.rows(), 20);
    for (uint64_t seed : {uint64_t{3}, uint64_t{7}}) {
        LabelledPoints pts = RoomVertices(seed);
        Augment(0.7, 1.05, Eigen::Vector3d(0.3, -0.2, 0.0), &pts);  // a TTA-like view
        const PointAccuracy a = BackboneAccuracy(*bb, pts, protos);
        const double mean_class = MeanClassAccuracy(a);
        int present = 0;
        for (double c : a.per_class) present += std::isnan(c) ? 0 : 1;
        std::printf(
            "validation seed %llu: accuracy %.3f over %lld labelled points, mean class "
            "accuracy %.3f over %d classes, wall %.3f, floor %.3f\n",
            static_cast<unsigned long long>(seed), a.accuracy, static_cast<long long>(a.labelled),
            mean_class, present, a.per_class[0], a.per_class[1]);
        // Chance is 1 / 20 (uniform) and about 0.4 (always "wall"); both are far below.
        EXPECT_GT(a.accuracy, 0.6) << "seed " << seed;
        EXPECT_GT(mean_class, 2.0 / 20.0) << "seed " << seed;
        EXPECT_GT(a.per_class[0], 0.6) << "wall, seed " << seed;
        EXPECT_GT(a.per_class[1], 0.9) << "floor, seed " << seed;
    }
}

// A robot's map is partial: the walk of `utto synth` sees no ceiling, the walls to about 2 m and
// the furniture from one side. Weights trained on whole rooms only score about 0.7 here; the
// committed weights, which also learnt partial maps, score 0.866 / 0.866 (mean class 0.776 /
// 0.816).
TEST(BuiltinBackboneValidation, PartialMapOfOneScan) {
    const auto bb = models::MakeBackbone("builtin");
    const core::MatrixXfR protos = BuiltinScanNet20Prototypes();
    for (uint64_t seed : {uint64_t{3}, uint64_t{7}}) {
        LabelledPoints pts = RoomScanSamples(seed, 0.02, 0.002, 11);
        Augment(-0.4, 0.95, Eigen::Vector3d(-0.5, 0.4, 0.0), &pts);
        const PointAccuracy a = BackboneAccuracy(*bb, pts, protos);
        std::printf(
            "validation seed %llu, one scan's part: accuracy %.3f over %lld labelled points, mean "
            "class "
            "accuracy %.3f, wall %.3f, floor %.3f\n",
            static_cast<unsigned long long>(seed), a.accuracy, static_cast<long long>(a.labelled),
            MeanClassAccuracy(a), a.per_class[0], a.per_class[1]);
        EXPECT_GT(a.accuracy, 0.75) << "seed " << seed;
        EXPECT_GT(MeanClassAccuracy(a), 0.6) << "seed " << seed;
        EXPECT_GT(a.per_class[1], 0.9) << "floor, seed " << seed;
    }
}

double Area(const core::Scene& m) {
    double a = 0.0;
    for (Eigen::Index f = 0; f < m.faces.rows(); ++f) {
        const Eigen::Vector3d p0 = m.positions.row(m.faces(f, 0)).transpose().cast<double>();
        const Eigen::Vector3d p1 = m.positions.row(m.faces(f, 1)).transpose().cast<double>();
        const Eigen::Vector3d p2 = m.positions.row(m.faces(f, 2)).transpose().cast<double>();
        a += 0.5 * (p1 - p0).cross(p2 - p0).norm();
    }
    return a;
}

// The partial map samples the surface that scan sees, at the spacing asked: its count is that
// surface's area / spacing^2 (computed here from the scan's own poses), a share of the room's.
TEST(BackboneTrainingData, ScanSamplesCoverWhatTheScanSees) {
    const uint64_t seed = 100003;  // a train seed, as training uses
    synth::RoomOptions ro;
    ro.seed = seed;
    const synth::Room room = synth::GenerateRoom(ro);
    const synth::Trajectory scan = synth::MakeTrajectory(room, synth::TrajectoryOptions{}, seed);
    const double seen =
        Area(synth::ScannedSurface(room.mesh, scan.poses, render::PinholeIntrinsics{}));
    const double whole = Area(room.mesh);
    const double spacing = 0.02;
    const LabelledPoints part = RoomScanSamples(seed, spacing, 0.0, 5);
    const LabelledPoints all = RoomSurfaceSamples(seed, spacing, 0.0, 5);
    const double n_part = static_cast<double>(part.positions.rows()),
                 n_all = static_cast<double>(all.positions.rows());
    std::printf("seen %.1f of %.1f m2; %lld of %lld samples\n", seen, whole,
                static_cast<long long>(part.positions.rows()),
                static_cast<long long>(all.positions.rows()));
    EXPECT_NEAR(n_part, seen / (spacing * spacing), 0.02 * n_part);
    EXPECT_NEAR(n_all, whole / (spacing * spacing), 0.02 * n_all);
    EXPECT_LT(seen, 0.8 * whole);
    EXPECT_GT(seen, 0.05 * whole);
    ASSERT_EQ(part.label.size(), static_cast<size_t>(part.positions.rows()));
    int64_t labelled = 0;
    for (int l : part.label) labelled += l >= 0 ? 1 : 0;
    EXPECT_GT(static_cast<double>(labelled), 0.5 * n_part);
}

// --scan-share picks which scenes are partial maps: 1 (every scene) trains other weights than 0
// (every scene whole), the same configuration gives the same weights, and a share outside [0, 1]
// is refused before anything is written.
TEST(BackboneTrainingData, ScanShareChangesTheTrainingAndIsValidated) {
    const std::filesystem::path dir =
        std::filesystem::temp_directory_path() / "utto_test_scan_share";
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    auto train = [&](double share, const std::string& name) {
        TrainBackboneConfig c;
        c.out = (dir / name).string();
        c.scenes = 2;
        c.first_seed = 100000;
        c.epochs = 1;
        c.samples_per_scene = 300;
        c.val_seeds.clear();
        c.scan_share = share;
        RunTrainBackbone(c);
        return models::ReadBackboneWeights(c.out).mlp;  // the note holds the path and timings
    };
    auto same = [](const models::Mlp& a, const models::Mlp& b) {
        if (a.input_mean != b.input_mean || a.input_scale != b.input_scale ||
            a.layers.size() != b.layers.size())
            return false;
        for (size_t l = 0; l < a.layers.size(); ++l)
            if (a.layers[l].weight != b.layers[l].weight || a.layers[l].bias != b.layers[l].bias)
                return false;
        return true;
    };
    const models::Mlp whole = train(0.0, "a.bin"), part = train(1.0, "b.bin"),
                      again = train(1.0, "c.bin");
    EXPECT_FALSE(same(whole, part));
    EXPECT_TRUE(same(part, again));
    TrainBackboneConfig bad;
    bad.out = (dir / "bad.bin").string();
    bad.scan_share = 1.5;
    try {
        RunTrainBackbone(bad);
        ADD_FAILURE() << "scan_share 1.5 was accepted";
    } catch (const core::ConfigError& e) {
        EXPECT_NE(std::string(e.what()).find("scan_share"), std::string::npos) << e.what();
    }
    EXPECT_FALSE(std::filesystem::exists(bad.out));
    std::filesystem::remove_all(dir);
}

TEST(BuiltinBackboneValidation, OpenVocabularyCouchForSofa) {
    // The output is a text-space vector: any class name can be compared with it.
    const auto bb = models::MakeBackbone("builtin");
    const core::MatrixXfR protos = BuiltinScanNet20Prototypes();
    std::vector<std::string> names = eval::BuiltinLabelSet("scannet20").names;
    for (std::string& n : names) {
        if (n == "sofa") n = "couch";
    }
    const core::MatrixXfR couch = models::MakeTextEncoder("builtin")
                                      ->Encode(names, models::ClipSevenTemplates())
                                      .Prototypes();
    const LabelledPoints pts = RoomVertices(3);
    const core::MatrixXfR e = bb->Embed(pts.positions, pts.normals);
    const core::MatrixXfR a = e * protos.transpose(), b = e * couch.transpose();
    int64_t same = 0;
    for (Eigen::Index i = 0; i < e.rows(); ++i) {
        Eigen::Index ia = 0, ib = 0;
        a.row(i).maxCoeff(&ia);
        b.row(i).maxCoeff(&ib);
        same += ia == ib ? 1 : 0;
    }
    EXPECT_GT(double(same) / double(e.rows()), 0.95);
}

TEST(BuiltinBackboneValidation, Deterministic) {
    const auto bb = models::MakeBackbone("builtin");
    const LabelledPoints pts = RoomVertices(5);
    EXPECT_EQ(bb->Embed(pts.positions, pts.normals), bb->Embed(pts.positions, pts.normals));
}

}  // namespace
}  // namespace utto::training

// `utto eval` end to end: PLY transfer, formats, and bad input (clear error, nothing written).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>

#include "../common/temp_dir.hpp"
#include "utto/core/error.hpp"
#include "utto/eval/io/label_files.hpp"
#include "utto/io/ply.hpp"
#include "utto/io/provenance.hpp"
#include "utto/pipelines/evaluate.hpp"

namespace utto::pipelines {
namespace {
namespace fs = std::filesystem;

// A 10 x 10 grid of vertices 10 cm apart; wall on the left half, floor on the right.
core::Scene Grid(float dx) {
    core::Scene s;
    s.positions.resize(100, 3);
    std::vector<double> labels(100);
    for (int i = 0; i < 100; ++i) {
        s.positions.row(i) << 0.1f * static_cast<float>(i % 10) + dx,
            0.1f * static_cast<float>(i / 10), 0.0f;
        labels[static_cast<size_t>(i)] = i % 10 < 5 ? 1 : 2;
    }
    s.scalars["label"] = labels;
    return s;
}

TEST(EvalPipeline, TransfersPlyPredictionsAndWritesTheDocument) {
    testing::TempDir dir;
    io::WritePly(dir.File("gt.ply"), Grid(0.0f));
    core::Scene pred = Grid(0.02f);  // 2 cm shift: every vertex keeps its nearest partner
    pred.scalars["label"][0] = 13;   // outside scannet20 -> false negative of wall
    io::WritePly(dir.File("pred.ply"), pred);
    EvalOptions o;
    const EvalResult r =
        RunEval(dir.File("pred.ply"), dir.File("gt.ply"), o, dir.File("out/metrics.json"));
    EXPECT_EQ(r.transfer_mode, "nearest");
    EXPECT_EQ(r.metrics.outside, 1);
    EXPECT_EQ(r.metrics.missed, 0);
    const nlohmann::json doc = io::ReadJson(dir.File("out/metrics.json"));
    EXPECT_NEAR(doc["miou"].get<double>(), (49.0 / 50.0 + 1.0) / 2.0, 1e-12);
    EXPECT_NEAR(doc["macc"].get<double>(), (49.0 / 50.0 + 1.0) / 2.0, 1e-12);
    EXPECT_EQ(doc["num_points"], 100);
    EXPECT_EQ(doc["convention"], "scannet");
    EXPECT_EQ(doc["label_set"]["name"], "scannet20");
    EXPECT_EQ(doc["confusion"]["counts"].size(), 20u);
    EXPECT_EQ(doc["confusion"]["counts"][0][20], 1);  // the outside column of wall
    EXPECT_EQ(doc["setting"], "private");
    EXPECT_EQ(doc["inputs"]["gt"]["crc32"], io::FileCrc32(dir.File("gt.ply")));

    // A 6 cm shift: the columns x = 0.0 of the reference have no prediction within 5 cm.
    io::WritePly(dir.File("far.ply"), Grid(0.06f));
    o.convention = "openscene";
    const EvalResult far =
        RunEval(dir.File("far.ply"), dir.File("gt.ply"), o, dir.File("far.json"));
    EXPECT_EQ(far.metrics.missed, 10);
    o.transfer.max_distance = 0.0;  // no cap: nothing is missed
    EXPECT_EQ(
        RunEval(dir.File("far.ply"), dir.File("gt.ply"), o, dir.File("far2.json")).metrics.missed,
        0);

    // -1 is no prediction (what fuse2d writes where no frame saw a vertex): a miss, carried
    // through the transfer, and a false negative of the true class.
    core::Scene unseen = Grid(0.02f);
    unseen.scalars["label"][3] = -1;
    unseen.scalars["label"][7] = -1;
    io::WritePly(dir.File("unseen.ply"), unseen);
    o.convention = "scannet";
    const EvalResult u =
        RunEval(dir.File("unseen.ply"), dir.File("gt.ply"), o, dir.File("unseen.json"));
    EXPECT_EQ(u.metrics.missed, 2);
    EXPECT_NEAR(u.metrics.mean_iou, (49.0 / 50.0 + 49.0 / 50.0) / 2.0, 1e-12);
    // -1 stays bad input in a ground truth, and -2 in a prediction.
    unseen.scalars["label"][3] = -2;
    io::WritePly(dir.File("minus2.ply"), unseen);
    EXPECT_THROW(RunEval(dir.File("minus2.ply"), dir.File("gt.ply"), o, dir.File("m2.json")),
                 core::FileError);
    EXPECT_THROW(RunEval(dir.File("gt.ply"), dir.File("unseen.ply"), o, dir.File("m3.json")),
                 core::FileError);
}

TEST(EvalPipeline, TextFilesAndIdenticalVertexSets) {
    testing::TempDir dir;
    io::WritePly(dir.File("gt.ply"), Grid(0.0f));
    std::vector<int32_t> labels(100, 2);
    eval::io::WriteLabelText(dir.File("pred.txt"), labels);
    const EvalResult r = RunEval(dir.File("pred.txt"), dir.File("gt.ply"), {}, dir.File("m.json"));
    EXPECT_EQ(r.transfer_mode, "identity");
    EXPECT_NEAR(r.metrics.mean_iou, (0.0 + 0.5) / 2.0, 1e-12);
    io::WritePly(dir.File("same.ply"), Grid(0.0f));
    EXPECT_EQ(
        RunEval(dir.File("same.ply"), dir.File("gt.ply"), {}, dir.File("s.json")).transfer_mode,
        "identity");
}

// Every bad input throws an error naming the problem, and writes nothing.
TEST(EvalPipeline, BadInputWritesNothing) {
    testing::TempDir dir;
    eval::io::WriteLabelText(dir.File("gt.txt"), std::vector<int32_t>{1, 2, 3, 4});
    eval::io::WriteLabelText(dir.File("pred.txt"), std::vector<int32_t>{1, 2, 3, 4});
    eval::io::WriteLabelText(dir.File("short.txt"), std::vector<int32_t>{1, 2, 3});
    eval::io::WriteLabelText(dir.File("outside.txt"), std::vector<int32_t>{1, 2, 41, 4});
    eval::io::WriteLabelText(dir.File("negative.txt"), std::vector<int32_t>{1, -3, 2, 4});
    eval::io::WriteLabelText(dir.File("ignored.txt"), std::vector<int32_t>{0, 0, 13, 0});
    testing::WriteBytes(dir.File("empty.txt"), "");
    core::Scene no_label = Grid(0.0f);
    no_label.scalars.clear();
    io::WritePly(dir.File("nolabel.ply"), no_label);
    const std::string out = dir.File("m.json");
    auto expect_error = [&](const std::string& pred, const std::string& gt, const EvalOptions& o,
                            const std::string& must_mention) {
        try {
            RunEval(pred, gt, o, out);
            ADD_FAILURE() << "no error for " << pred << " vs " << gt;
        } catch (const core::Error& e) {
            EXPECT_NE(std::string(e.what()).find(must_mention), std::string::npos) << e.what();
        }
        EXPECT_FALSE(fs::exists(out));
        for (const auto& entry : fs::directory_iterator(dir.path())) {
            EXPECT_EQ(entry.path().string().find(".tmp-"), std::string::npos) << entry.path();
        }
    };
    EvalOptions unknown;
    unknown.label_set = "scannet30";
    expect_error(dir.File("pred.txt"), dir.File("gt.txt"), unknown, "unknown label set");
    expect_error(dir.File("short.txt"), dir.File("gt.txt"), {}, "3 ids but the ground truth");
    expect_error(dir.File("outside.txt"), dir.File("gt.txt"), {}, "line 3: id 41 is outside");
    expect_error(dir.File("pred.txt"), dir.File("outside.txt"), {}, "id 41 is outside");
    expect_error(dir.File("negative.txt"), dir.File("gt.txt"), {}, "line 2: id -3");
    expect_error(dir.File("empty.txt"), dir.File("gt.txt"), {}, "empty");
    expect_error(dir.File("pred.txt"), dir.File("empty.txt"), {}, "empty");
    expect_error(dir.File("pred.txt"), dir.File("ignored.txt"), {}, "nothing to score");
    expect_error(dir.File("pred.txt"), dir.File("nolabel.ply"), {}, "pass --gt-format");
    expect_error(dir.File("nolabel.ply"), dir.File("gt.txt"), {}, "vertex property label");
    expect_error(dir.File("pred.txt"), dir.File("missing.txt"), {}, "cannot open");
    EvalOptions bad_convention;
    bad_convention.convention = "nyu";
    expect_error(dir.File("pred.txt"), dir.File("gt.txt"), bad_convention, "convention");
    EvalOptions no_mapping;
    no_mapping.gt_format = "matterport";
    expect_error(dir.File("pred.txt"), dir.File("gt.txt"), no_mapping, "--mapping");
    io::WritePly(dir.File("s_vh_clean_2.labels.ply"), Grid(0.0f));
    EvalOptions s200;
    s200.label_set = "scannet200";
    expect_error(dir.File("pred.txt"), dir.File("s_vh_clean_2.labels.ply"), s200, "NYU40 ids");
    EvalOptions bad_dist;
    bad_dist.transfer.max_distance = -0.1;
    expect_error(dir.File("pred.txt"), dir.File("gt.txt"), bad_dist, "max_distance");
}

#ifdef UTTO_BINARY
// The command line: exit code 2 with the message, no file; exit 0 and the file on success.
TEST(EvalCommand, ExitCodesAndOutputs) {
    testing::TempDir dir;
    eval::io::WriteLabelText(dir.File("gt.txt"), std::vector<int32_t>{1, 2, 3, 4});
    eval::io::WriteLabelText(dir.File("short.txt"), std::vector<int32_t>{1, 2, 3});
    const std::string bin = UTTO_BINARY;
    const std::string bad = bin + " -q eval --pred " + dir.File("short.txt") + " --gt " +
                            dir.File("gt.txt") + " --out " + dir.File("bad.json") + " > " +
                            dir.File("err.txt") + " 2>&1";
    const int rc = std::system(bad.c_str());
    EXPECT_EQ(WEXITSTATUS(rc), 2);
    EXPECT_FALSE(fs::exists(dir.File("bad.json")));
    EXPECT_NE(testing::ReadBytes(dir.File("err.txt")).find("short.txt"), std::string::npos);
    const std::string good =
        bin + " -q eval --pred " + dir.File("gt.txt") + " --gt " + dir.File("gt.txt") +
        " --labelset scannet40 --convention openscene --max-dist 0.05 --out " + dir.File("ok.json");
    EXPECT_EQ(WEXITSTATUS(std::system(good.c_str())), 0);
    const nlohmann::json doc = io::ReadJson(dir.File("ok.json"));
    EXPECT_DOUBLE_EQ(doc["miou"].get<double>(), 1.0);
    EXPECT_EQ(doc["convention"], "openscene");
    EXPECT_EQ(doc["label_set"]["name"], "scannet40");
}
#endif

}  // namespace
}  // namespace utto::pipelines

// Ground-truth readers on hand-made ScanNet and Matterport files (and the real mapping tables).
#include <gtest/gtest.h>

#include "../common/data_dir.hpp"
#include "../common/temp_dir.hpp"
#include "utto/core/error.hpp"
#include "utto/eval/io/ground_truth.hpp"
#include "utto/eval/io/mappings.hpp"
#include "utto/io/ply.hpp"

namespace utto::eval::io {
namespace {

std::string LabelsDir() { return testing::DataDir() + "/labels"; }

core::Scene Strip(int n) {
    core::Scene s;
    s.positions.resize(n, 3);
    for (int i = 0; i < n; ++i) s.positions.row(i) << static_cast<float>(i), 0.0f, 0.0f;
    return s;
}

TEST(MatterportCategoryMap, ReadsTheRealTable) {
    UTTO_REQUIRE_DATA("labels/matterport/category_mapping.tsv");
    const auto map = ReadMatterportCategoryMap(LabelsDir() + "/matterport/category_mapping.tsv");
    ASSERT_EQ(map.size(), 1660u);  // 1659 categories + entry 0
    EXPECT_EQ(map[0], 0);
    EXPECT_EQ(map[1], 1);     // wall
    EXPECT_EQ(map[2], 8);     // door
    EXPECT_EQ(map[1240], 0);  // 'storage' has no nyu40id
}

// Five vertices, faces with chosen categories. Rows of the real table: 1 wall (nyu 1), 2 door (8).
TEST(MatterportMesh, MajorityVotePerVertex) {
    UTTO_REQUIRE_DATA("labels/matterport/category_mapping.tsv");
    const auto map = ReadMatterportCategoryMap(LabelsDir() + "/matterport/category_mapping.tsv");
    int blinds = -1;  // a category row whose nyu40 id (13) is not one of Matterport's 21 classes
    for (size_t k = 1; k < map.size(); ++k) {
        if (map[k] == 13) {
            blinds = static_cast<int>(k);
            break;
        }
    }
    ASSERT_GT(blinds, 0);
    testing::TempDir dir;
    core::Scene s = Strip(6);
    s.faces.resize(4, 3);
    s.faces << 0, 1, 2, 0, 1, 3, 0, 2, 3, 1, 2, 4;
    // categories: wall, door, door, blinds. Vertex 5 has no face.
    s.face_scalars["category_id"] = {1, 2, 2, static_cast<double>(blinds)};
    utto::io::WritePly(dir.File("region0.ply"), s);
    const std::string tsv = LabelsDir() + "/matterport/category_mapping.tsv";
    const LabelledVertices all = ReadMatterportMesh(dir.File("region0.ply"), tsv);
    // v0: wall, door, door -> door(8); v1: wall, door, blinds -> tie 1/8/13 -> smallest (1)
    // v2: wall, door, blinds -> 1; v3: door, door -> 8; v4: blinds -> 13; v5: none -> 0
    EXPECT_EQ(all.labels, (std::vector<int32_t>{8, 1, 1, 8, 13, 0}));
    MatterportVoteOptions vote;
    vote.evaluated_ids = {8, 1};  // door before wall; blinds becomes unlabeled (0) before the vote
    const LabelledVertices mp = ReadMatterportMesh(dir.File("region0.ply"), tsv, vote);
    // v1: wall, door, 0 -> a three-way tie goes to 0 (first in [0, 8, 1]); v4: 0
    EXPECT_EQ(mp.labels, (std::vector<int32_t>{8, 0, 0, 8, 0, 0}));
    EXPECT_EQ(mp.positions.rows(), 6);

    core::Scene no_cat = Strip(3);
    no_cat.faces.resize(1, 3);
    no_cat.faces << 0, 1, 2;
    utto::io::WritePly(dir.File("plain.ply"), no_cat);
    EXPECT_THROW(ReadMatterportMesh(dir.File("plain.ply"), tsv), core::FileError);
    s.face_scalars["category_id"] = {1, 2, 2, 5000};
    utto::io::WritePly(dir.File("badcat.ply"), s);
    EXPECT_THROW(ReadMatterportMesh(dir.File("badcat.ply"), tsv), core::FileError);
}

TEST(ScanNetAggregation, MapsRawCategoriesThroughTheTsv) {
    UTTO_REQUIRE_DATA("labels/openscene/scannetv2-labels.combined.tsv");
    testing::TempDir dir;
    const std::string id = "scene0999_00";
    utto::io::WritePly(dir.File(id + "_vh_clean_2.ply"), Strip(6));
    testing::WriteBytes(dir.File(id + "_vh_clean_2.0.010000.segs.json"),
                        R"({"segIndices": [10, 10, 11, 12, 13, 14]})");
    // chair -> nyu40 5 / ScanNet200 2; wall -> 1 / 1; 'not a category' -> 0;
    // segment 12 is listed by two groups: the later one wins.
    testing::WriteBytes(dir.File(id + ".aggregation.json"), R"({"segGroups": [
        {"id": 0, "label": "chair", "segments": [10, 12]},
        {"id": 1, "label": "wall", "segments": [11]},
        {"id": 2, "label": "not a category", "segments": [13]},
        {"id": 3, "label": "wall", "segments": [12]}]})");
    const std::string tsv = LabelsDir() + "/openscene/scannetv2-labels.combined.tsv";
    const auto nyu = ReadScanNetAggregation(dir.File(id + "_vh_clean_2.ply"), tsv, "nyu40id");
    EXPECT_EQ(nyu.labels, (std::vector<int32_t>{5, 5, 1, 1, 0, 0}));
    const auto s200 = ReadScanNetAggregation(dir.File(id + "_vh_clean_2.ply"), tsv, "id");
    EXPECT_EQ(s200.labels, (std::vector<int32_t>{2, 2, 1, 1, 0, 0}));
    EXPECT_EQ(s200.positions.rows(), 6);

    testing::WriteBytes(dir.File(id + "_vh_clean_2.0.010000.segs.json"),
                        R"({"segIndices": [10, 10]})");
    EXPECT_THROW(ReadScanNetAggregation(dir.File(id + "_vh_clean_2.ply"), tsv, "id"),
                 core::FileError);
    EXPECT_THROW(ReadScanNetAggregation(dir.File("other.ply"), tsv, "id"), core::FileError);
}

TEST(ScanNetLabels, ReadsLabelsPlyAndChecksTheMesh) {
    testing::TempDir dir;
    core::Scene s = Strip(4);
    s.scalars["label"] = {1, 5, 0, 39};
    utto::io::WritePly(dir.File("s_vh_clean_2.labels.ply"), s);
    utto::io::WritePly(dir.File("s_vh_clean_2.ply"), Strip(4));
    utto::io::WritePly(dir.File("short.ply"), Strip(3));
    const auto gt =
        ReadScanNetLabels(dir.File("s_vh_clean_2.labels.ply"), dir.File("s_vh_clean_2.ply"));
    EXPECT_EQ(gt.labels, (std::vector<int32_t>{1, 5, 0, 39}));
    EXPECT_THROW(ReadScanNetLabels(dir.File("s_vh_clean_2.labels.ply"), dir.File("short.ply")),
                 core::FileError);
    EXPECT_THROW(ReadScanNetLabels(dir.File("short.ply")), core::FileError);  // no label property
    s.scalars["label"] = {1, 5.5, 0, 39};
    s.scalars["instance"] = {0, 0, 0, 0};
    utto::io::PlyWriteOptions as_float;
    as_float.integer_scalars.clear();
    utto::io::WritePly(dir.File("frac.ply"), s, as_float);
    EXPECT_THROW(ReadSynthRoomsGroundTruth(dir.File("frac.ply")), core::FileError);
}

TEST(LabelText, ReadsOneIdPerLineAndRejectsGarbage) {
    testing::TempDir dir;
    testing::WriteBytes(dir.File("a.txt"), "1\n2\r\n 40 \n");
    EXPECT_EQ(ReadLabelText(dir.File("a.txt")), (std::vector<int32_t>{1, 2, 40}));
    testing::WriteBytes(dir.File("empty.txt"), "");
    EXPECT_THROW(ReadLabelText(dir.File("empty.txt")), core::FileError);
    testing::WriteBytes(dir.File("float.txt"), "1\n2.5\n");
    try {
        ReadLabelText(dir.File("float.txt"));
        FAIL();
    } catch (const core::FileError& e) {
        EXPECT_NE(std::string(e.what()).find("line 2"), std::string::npos) << e.what();
    }
    testing::WriteBytes(dir.File("gap.txt"), "1\n\n2\n");
    EXPECT_THROW(ReadLabelText(dir.File("gap.txt")), core::FileError);
    testing::WriteBytes(dir.File("trailing.txt"), "1\n2\n\n\r\n");
    EXPECT_EQ(ReadLabelText(dir.File("trailing.txt")), (std::vector<int32_t>{1, 2}));
    testing::WriteBytes(dir.File("blank.txt"), "\n\n");
    EXPECT_THROW(ReadLabelText(dir.File("blank.txt")), core::FileError);
    EXPECT_THROW(ReadLabelText(dir.File("missing.txt")), core::FileError);
}

}  // namespace
}  // namespace utto::eval::io

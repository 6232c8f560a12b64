// Built-in label sets against the dataset tables in ../shared/data/labels; label-set files.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "../common/data_dir.hpp"
#include "../common/temp_dir.hpp"
#include "utto/core/error.hpp"
#include "utto/eval/io/label_files.hpp"
#include "utto/eval/io/mappings.hpp"
#include "utto/eval/label_set.hpp"

namespace utto::eval {
namespace {

// Rows of a tab-separated file with a header: the columns `id_col`, `name_col`.
std::vector<std::pair<int, std::string>> ReadPairs(const std::string& path, int id_col,
                                                   int name_col) {
    std::ifstream in(path);
    EXPECT_TRUE(in.good()) << path;
    std::vector<std::pair<int, std::string>> out;
    std::string line;
    bool header = true;
    while (std::getline(in, line)) {
        if (!line.empty() && line.back() == '\r') line.pop_back();
        if (line.empty() || line[0] == '#') continue;
        if (header) {
            header = false;
            continue;
        }
        std::vector<std::string> cols;
        std::stringstream ss(line);
        std::string c;
        while (std::getline(ss, c, '\t')) cols.push_back(c);
        out.emplace_back(std::stoi(cols[static_cast<size_t>(id_col)]),
                         cols[static_cast<size_t>(name_col)]);
    }
    return out;
}

void ExpectSame(const LabelSet& set, const std::vector<std::pair<int, std::string>>& rows) {
    ASSERT_EQ(set.ids.size(), rows.size()) << set.name;
    for (size_t i = 0; i < rows.size(); ++i) {
        EXPECT_EQ(set.ids[i], rows[i].first) << set.name << " row " << i;
        EXPECT_EQ(set.names[i], rows[i].second) << set.name << " row " << i;
    }
}

TEST(LabelSet, BuiltinsMatchTheDatasetTables) {
    UTTO_REQUIRE_DATA("labels");
    const std::string labels = testing::DataDir() + "/labels";
    ExpectSame(BuiltinLabelSet("scannet20"),
               ReadPairs(labels + "/scannet/scannet20_classes.tsv", 1, 2));
    ExpectSame(BuiltinLabelSet("scannet200"),
               ReadPairs(labels + "/scannet/scannet200_classes.tsv", 1, 2));
    ExpectSame(BuiltinLabelSet("matterport21"),
               ReadPairs(labels + "/openscene/matterport21_classes.tsv", 1, 2));
    auto nyu = ReadPairs(labels + "/openscene/nyu40_classes.tsv", 0, 1);
    for (auto& [id, name] : nyu) {
        if (name == "refridgerator")
            name = "refrigerator";  // the TSV's spelling, corrected for prompts
    }
    ExpectSame(BuiltinLabelSet("scannet40"), nyu);
    for (const auto& name : BuiltinLabelSetNames())
        EXPECT_NO_THROW(BuiltinLabelSet(name).Validate());
}

TEST(LabelSet, ScanNet200IdsResolveInTheLabelTsv) {
    UTTO_REQUIRE_DATA("labels/openscene/scannetv2-labels.combined.tsv");
    const auto map = io::ReadScanNetLabelMap(
        testing::DataDir() + "/labels/openscene/scannetv2-labels.combined.tsv", "id");
    const auto nyu = io::ReadScanNetLabelMap(
        testing::DataDir() + "/labels/openscene/scannetv2-labels.combined.tsv", "nyu40id");
    EXPECT_EQ(map.at("chair"), 2);
    EXPECT_EQ(nyu.at("chair"), 5);
    EXPECT_EQ(nyu.at("wall"), 1);
    const LabelSet s200 = BuiltinLabelSet("scannet200");
    int max_id = 0;
    for (const auto& [raw, id] : map) max_id = std::max(max_id, id);
    EXPECT_EQ(s200.max_id, max_id);  // the id space covers every id the TSV can produce
}

TEST(LabelSet, UnknownNameIsAClearError) {
    try {
        BuiltinLabelSet("scannet21");
        FAIL() << "no error";
    } catch (const core::ConfigError& e) {
        EXPECT_NE(std::string(e.what()).find("scannet21"), std::string::npos);
        EXPECT_NE(std::string(e.what()).find("matterport21"), std::string::npos);
    }
    EXPECT_THROW(io::ResolveLabelSet("/no/such/file.tsv"), core::ConfigError);
}

TEST(LabelSetFile, ReadsHeaderedAndPlainFiles) {
    testing::TempDir dir;
    testing::WriteBytes(
        dir.File("a.tsv"),
        "# my classes\n# space: nyu40\nid\tname\tr\tg\tb\n1\twall\t1\t2\t3\n5\tchair\t4\t5\t6\n");
    const LabelSet a = io::ReadLabelSetFile(dir.File("a.tsv"));
    EXPECT_EQ(a.ids, (std::vector<int>{1, 5}));
    EXPECT_EQ(a.names[1], "chair");
    EXPECT_EQ(a.colors[1], (std::array<uint8_t, 3>{4, 5, 6}));
    EXPECT_EQ(a.space, IdSpace::kNyu40);
    EXPECT_EQ(a.max_id, 40);
    testing::WriteBytes(dir.File("b.txt"), "3\tlamp\r\n7\tdesk\r\n");
    const LabelSet b = io::ResolveLabelSet(dir.File("b.txt"));
    EXPECT_EQ(b.ids, (std::vector<int>{3, 7}));
    EXPECT_EQ(b.max_id, 7);
    EXPECT_EQ(b.space, IdSpace::kCustom);
    testing::WriteBytes(dir.File("dup.tsv"), "1\twall\n1\tfloor\n");
    EXPECT_THROW(io::ReadLabelSetFile(dir.File("dup.tsv")), core::FileError);
    testing::WriteBytes(dir.File("empty.tsv"), "# nothing\n");
    EXPECT_THROW(io::ReadLabelSetFile(dir.File("empty.tsv")), core::FileError);
    testing::WriteBytes(dir.File("bad.tsv"), "1\twall\nx\tfloor\n");
    EXPECT_THROW(io::ReadLabelSetFile(dir.File("bad.tsv")), core::FileError);
}

}  // namespace
}  // namespace utto::eval

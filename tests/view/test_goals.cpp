// goals.json and trajectory.txt readers: a hand-written file in the documented format, and errors
// that name the file and the field.
#include <gtest/gtest.h>

#include "fixture.hpp"
#include "utto/core/error.hpp"
#include "utto/view/goals.hpp"
#include "utto/view/trajectory.hpp"

namespace utto::view {
namespace {

TEST(Goals, ReadsQueriesCandidatesAndNoMatch) {
    testing::TempDir dir;
    const std::string run = testing::MakeGroundRun(dir, dir.File("map.ply"));
    const auto goals = ReadGoals(run + "/goals.json");
    ASSERT_EQ(goals.size(), 2u);
    EXPECT_EQ(goals[0].query, "couch");
    EXPECT_EQ(goals[0].class_name, "sofa");
    EXPECT_EQ(goals[0].class_id, 6);
    EXPECT_DOUBLE_EQ(goals[0].cosine, 0.83);
    ASSERT_EQ(goals[0].candidates.size(), 2u);
    EXPECT_EQ(goals[0].candidates[1].rank, 2);
    EXPECT_DOUBLE_EQ(goals[0].candidates[1].yaw, 1.5708);
    EXPECT_FALSE(goals[0].candidates[1].reachable);
    EXPECT_DOUBLE_EQ(goals[0].candidates[0].path_length, 2.3);
    EXPECT_DOUBLE_EQ(goals[0].candidates[1].path_length, -1.0);
    EXPECT_TRUE(goals[1].class_name.empty());
    EXPECT_EQ(goals[1].no_match, "best cosine 0.21 < --min-similarity 0.5");
    EXPECT_TRUE(goals[1].candidates.empty());
}

void ExpectError(const testing::TempDir& dir, const std::string& text, const std::string& field) {
    const std::string path = dir.File("g.json");
    testing::WriteBytes(path, text);
    try {
        ReadGoals(path);
        ADD_FAILURE() << "no error for " << text;
    } catch (const core::FileError& e) {
        EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
}

TEST(Goals, ErrorsNameFileAndField) {
    testing::TempDir dir;
    ExpectError(dir, "{}", "queries");
    ExpectError(dir, R"({"queries": [{"candidates": []}]})", "queries[0].query");
    ExpectError(dir, R"({"queries": [{"query": "a", "candidates": [{"rank": 1}]}]})",
                "queries[0].candidates[0].goal");
    ExpectError(
        dir,
        R"({"queries": [{"query": "a", "candidates": [{"goal": {"x": 1, "y": "2", "yaw": 0}}]}]})",
        "queries[0].candidates[0].goal.y");
    ExpectError(dir, "{not json", "g.json");
}

TEST(Trajectory, ReadsTumPositions) {
    testing::TempDir dir;
    testing::WriteBytes(
        dir.File("t.txt"),
        "# timestamp tx ty tz qx qy qz qw\n0.0 1 2 3 0 0 0 1\n\n0.1 1.5 2 3 0 0 0 1\n");
    const auto p = ReadTumPositions(dir.File("t.txt"));
    ASSERT_EQ(p.size(), 2u);
    EXPECT_FLOAT_EQ(p[1].x(), 1.5f);
    EXPECT_FLOAT_EQ(p[0].z(), 3.0f);
    testing::WriteBytes(dir.File("bad.txt"), "0.0 1 2 3 0 0 0 1\n0.1 1 2\n");
    try {
        ReadTumPositions(dir.File("bad.txt"));
        ADD_FAILURE();
    } catch (const core::FileError& e) {
        EXPECT_NE(std::string(e.what()).find("line 2"), std::string::npos) << e.what();
    }
}

}  // namespace
}  // namespace utto::view

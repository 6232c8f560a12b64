// Loading run folders into a page scene, against the fixture's known fields.
#include <gtest/gtest.h>

#include "fixture.hpp"
#include "utto/core/error.hpp"
#include "utto/view/page.hpp"

namespace utto::view {
namespace {

TEST(ViewScene, SegmentRunWithReferenceAndTopThree) {
    testing::TempDir dir;
    const auto fx = testing::MakeSegmentedRun(dir, 20);
    const ViewScene s = LoadViewScene({fx.run_dir});
    ASSERT_EQ(s.NumVertices(), fx.vertices);
    ASSERT_EQ(s.classes.size(), 20u);
    std::vector<std::string> present;
    for (const int c : ClassesPresent(s.label, 20))
        present.push_back(s.classes[static_cast<size_t>(c)].name);
    EXPECT_EQ(present, fx.present);
    ASSERT_EQ(s.ground_truth.size(), s.label.size());
    ASSERT_EQ(s.backbone.size(), s.label.size());
    ASSERT_EQ(s.top_class.size(), 3 * s.label.size());
    int wrong = 0;
    for (int64_t v = 0; v < s.NumVertices(); ++v) {
        const auto i = static_cast<size_t>(v);
        const int c = s.label[i];
        const float x = s.positions(v, 0), y = s.positions(v, 1);
        EXPECT_EQ(s.ground_truth[i], x > 3.6f ? 1 : c);
        EXPECT_EQ(s.backbone[i], y < 1.0f ? 4 : c);
        EXPECT_EQ(s.top_class[3 * i], c);
        EXPECT_EQ(s.top_class[3 * i + 1], (c + 2) % 20);
        EXPECT_EQ(s.top_class[3 * i + 2], (c + 5) % 20);
        EXPECT_FLOAT_EQ(s.top_prob[3 * i + 1], 0.25f);
        EXPECT_NEAR(s.uncertainty[i], y / 3.0f, 1e-6);
        wrong += s.ground_truth[i] != c ? 1 : 0;
    }
    EXPECT_GT(wrong, 0);
    EXPECT_EQ(Colourings(s),
              (std::vector<std::string>{"label", "confidence", "uncertainty", "ground_truth",
                                        "correct", "backbone", "height"}));
}

TEST(ViewScene, ReferenceOnAnotherMeshIsTransferredByNearestVertex) {
    testing::TempDir dir;
    const auto fx = testing::MakeSegmentedRun(dir, 20);
    core::Scene other = io::ReadPly(fx.gt_path);
    other.positions.array() += 0.01f;  // same shape, shifted by 1 cm: nearest vertex is the twin
    other.positions.conservativeResize(other.positions.rows() - 20, 3);
    other.scalars["label"].resize(static_cast<size_t>(other.positions.rows()));
    other.faces.resize(0, 3);
    io::WritePly(dir.File("other_gt.ply"), other);
    const ViewScene s = LoadViewScene({fx.run_dir}, {dir.File("other_gt.ply")});
    const ViewScene direct = LoadViewScene({fx.run_dir});
    for (int64_t v = 0; v < s.NumVertices() - 20; ++v)
        EXPECT_EQ(s.ground_truth[static_cast<size_t>(v)],
                  direct.ground_truth[static_cast<size_t>(v)]);
}

TEST(ViewScene, GoalsAloneUseTheirMapAndBadFoldersAreErrors) {
    testing::TempDir dir;
    const auto fx = testing::MakeSegmentedRun(dir, 10);
    const std::string ground = testing::MakeGroundRun(dir, fx.gt_path);
    const ViewScene s = LoadViewScene({ground});
    EXPECT_EQ(s.NumVertices(), 100);
    EXPECT_TRUE(s.label.empty());
    EXPECT_EQ(s.goals.size(), 2u);
    EXPECT_EQ(Colourings(s), std::vector<std::string>{"height"});
    const ViewScene both = LoadViewScene({fx.run_dir, ground});
    EXPECT_EQ(both.goals.size(), 2u);
    EXPECT_FALSE(both.label.empty());

    std::filesystem::create_directories(dir.File("empty"));
    EXPECT_THROW(LoadViewScene({dir.File("empty")}), core::ConfigError);
    EXPECT_THROW(LoadViewScene({dir.File("missing")}), core::ConfigError);
    EXPECT_THROW(LoadViewScene({fx.run_dir, fx.run_dir}), core::ConfigError);
}

TEST(ViewScene, SubsetKeepsTheChosenVerticesFields) {
    testing::TempDir dir;
    const auto fx = testing::MakeSegmentedRun(dir, 10);
    const ViewScene s = LoadViewScene({fx.run_dir});
    const std::vector<int32_t> kept = {3, 50, 99};
    core::Faces3i faces(1, 3);
    faces << 0, 1, 2;
    const ViewScene t = SubsetVertices(s, kept, faces);
    ASSERT_EQ(t.NumVertices(), 3);
    for (size_t i = 0; i < kept.size(); ++i) {
        const auto k = static_cast<size_t>(kept[i]);
        EXPECT_EQ(t.positions.row(static_cast<Eigen::Index>(i)), s.positions.row(kept[i]));
        EXPECT_EQ(t.label[i], s.label[k]);
        EXPECT_EQ(t.top_class[3 * i + 2], s.top_class[3 * k + 2]);
        EXPECT_EQ(t.uncertainty[i], s.uncertainty[k]);
    }
}

}  // namespace
}  // namespace utto::view

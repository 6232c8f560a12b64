// Metrics against hand-made confusion matrices, for both conventions of docs/method.md §3.
#include <gtest/gtest.h>

#include <cmath>

#include "utto/core/error.hpp"
#include "utto/eval/confusion.hpp"
#include "utto/eval/metrics.hpp"

namespace utto::eval {
namespace {

// Ids 1, 2, 3, 4 evaluated; 5..9 exist in the id space but are not evaluated; 0 = unannotated.
LabelSet Small() {
    LabelSet s;
    s.name = "small";
    s.max_id = 9;
    s.ids = {1, 2, 3, 4};
    s.names = {"a", "b", "c", "d"};
    s.colors.assign(4, {0, 0, 0});
    s.Validate();
    return s;
}

// Ground truth / prediction pairs, by hand:
//   gt 1 (a): pred 1, 1, 1, 2, 7 (outside the set), miss, 3  -> TP 3, FN 4
//   gt 2 (b): pred 2, 2, 1                                   -> TP 2, FN 1
//   class c (3): absent from the ground truth, predicted once (by a vertex of a)
//   class d (4): absent and never predicted
//   gt 0 and gt 6: ignored (2 + 1 vertices), whatever they predict
struct Case {
    std::vector<int32_t> gt, pred;
};
Case HandMade() {
    Case c;
    auto add = [&](int32_t g, int32_t p) {
        c.gt.push_back(g);
        c.pred.push_back(p);
    };
    add(1, 1), add(1, 1), add(1, 1), add(1, 2), add(1, 7), add(1, kMissLabel), add(1, 3);
    add(2, 2), add(2, 2), add(2, 1);
    add(0, 1), add(0, 3), add(6, 2);
    return c;
}

TEST(Confusion, HandMadeCounts) {
    const LabelSet set = Small();
    const Case c = HandMade();
    const ConfusionMatrix m = Accumulate(c.gt, c.pred, set);
    ASSERT_EQ(m.num_classes, 4);
    // row a: pred a 3, b 1, c 1, d 0, outside 1, miss 1
    const int64_t row_a[] = {3, 1, 1, 0, 1, 1};
    const int64_t row_b[] = {1, 2, 0, 0, 0, 0};
    for (int k = 0; k < 6; ++k) {
        EXPECT_EQ(m.At(0, k), row_a[k]) << k;
        EXPECT_EQ(m.At(1, k), row_b[k]) << k;
        EXPECT_EQ(m.At(2, k), 0) << k;
        EXPECT_EQ(m.At(3, k), 0) << k;
    }
    EXPECT_EQ(m.ignored, 3);
    EXPECT_EQ(m.Evaluated(), 10);
}

TEST(Metrics, ScanNetConvention) {
    const LabelSet set = Small();
    const Case c = HandMade();
    const Metrics m = ComputeMetrics(Accumulate(c.gt, c.pred, set), set, Convention::kScanNet);
    // a: TP 3, FP 1 (gt b -> a), FN 4 (b, c, outside, miss) -> 3/8
    EXPECT_EQ(m.classes[0].tp, 3);
    EXPECT_EQ(m.classes[0].fp, 1);
    EXPECT_EQ(m.classes[0].fn, 4);
    EXPECT_DOUBLE_EQ(m.classes[0].iou, 3.0 / 8.0);
    EXPECT_DOUBLE_EQ(m.classes[0].accuracy, 3.0 / 7.0);
    // b: TP 2, FP 1 (gt a -> b), FN 1 -> 2/4 ; ignored gt 6 -> 2 is not a false positive
    EXPECT_DOUBLE_EQ(m.classes[1].iou, 0.5);
    EXPECT_DOUBLE_EQ(m.classes[1].accuracy, 2.0 / 3.0);
    // c: absent from the ground truth but predicted once: IoU 0, in the scannet mean; no accuracy
    EXPECT_DOUBLE_EQ(m.classes[2].iou, 0.0);
    EXPECT_TRUE(m.classes[2].in_mean_iou);
    EXPECT_TRUE(std::isnan(m.classes[2].accuracy));
    EXPECT_FALSE(m.classes[2].in_mean_accuracy);
    // d: absent and never predicted: undefined, left out
    EXPECT_TRUE(std::isnan(m.classes[3].iou));
    EXPECT_FALSE(m.classes[3].in_mean_iou);
    EXPECT_DOUBLE_EQ(m.mean_iou, (3.0 / 8.0 + 0.5 + 0.0) / 3.0);
    EXPECT_DOUBLE_EQ(m.mean_accuracy, (3.0 / 7.0 + 2.0 / 3.0) / 2.0);
    EXPECT_DOUBLE_EQ(m.overall_accuracy, 5.0 / 10.0);
    EXPECT_EQ(m.outside, 1);
    EXPECT_EQ(m.missed, 1);
    EXPECT_EQ(m.ignored, 3);
    EXPECT_EQ(m.evaluated, 10);
}

TEST(Metrics, OpenSceneConventionLeavesOutClassesWithoutGroundTruth) {
    const LabelSet set = Small();
    const Case c = HandMade();
    const Metrics m = ComputeMetrics(Accumulate(c.gt, c.pred, set), set, Convention::kOpenScene);
    EXPECT_DOUBLE_EQ(m.classes[2].iou, 0.0);  // still reported
    EXPECT_FALSE(m.classes[2].in_mean_iou);   // but not averaged
    EXPECT_DOUBLE_EQ(m.mean_iou, (3.0 / 8.0 + 0.5) / 2.0);
    EXPECT_DOUBLE_EQ(m.mean_accuracy, (3.0 / 7.0 + 2.0 / 3.0) / 2.0);
    // the two conventions differ exactly by class c
    const Metrics s = ComputeMetrics(Accumulate(c.gt, c.pred, set), set, Convention::kScanNet);
    EXPECT_GT(m.mean_iou, s.mean_iou);
}

TEST(Metrics, PerfectPredictionAndAllIgnored) {
    const LabelSet set = Small();
    const std::vector<int32_t> gt = {1, 2, 3, 4, 4, 0};
    const Metrics m = ComputeMetrics(Accumulate(gt, gt, set), set, Convention::kScanNet);
    EXPECT_DOUBLE_EQ(m.mean_iou, 1.0);
    EXPECT_DOUBLE_EQ(m.mean_accuracy, 1.0);
    const std::vector<int32_t> ignored = {0, 5, 9};
    const Metrics e =
        ComputeMetrics(Accumulate(ignored, ignored, set), set, Convention::kOpenScene);
    EXPECT_TRUE(std::isnan(e.mean_iou));
    EXPECT_EQ(e.ignored, 3);
}

TEST(Confusion, AggregatesBySummingMatrices) {
    const LabelSet set = Small();
    const Case c = HandMade();
    ConfusionMatrix total = Accumulate(c.gt, c.pred, set);
    total.Add(Accumulate(c.gt, c.pred, set));
    std::vector<int32_t> gt2 = c.gt, pred2 = c.pred;
    gt2.insert(gt2.end(), c.gt.begin(), c.gt.end());
    pred2.insert(pred2.end(), c.pred.begin(), c.pred.end());
    const ConfusionMatrix joint = Accumulate(gt2, pred2, set);
    EXPECT_EQ(total.counts, joint.counts);
    EXPECT_EQ(total.ignored, joint.ignored);
    EXPECT_THROW(total.Add(ConfusionMatrix::Zero(3)), core::Error);
}

TEST(Confusion, RejectsInvalidInput) {
    const LabelSet set = Small();
    const std::vector<int32_t> a = {1, 2}, b = {1};
    EXPECT_THROW(Accumulate(a, b, set), core::Error);
    const std::vector<int32_t> bad = {1, 10};
    EXPECT_THROW(Accumulate(bad, a, set), core::Error);
    EXPECT_THROW(Accumulate(a, bad, set), core::Error);
    EXPECT_EQ(FindInvalidId(bad, set, false), 1);
    const std::vector<int32_t> miss = {kMissLabel};
    EXPECT_EQ(FindInvalidId(miss, set, true), -1);
    EXPECT_EQ(FindInvalidId(miss, set, false), 0);
}

TEST(Confusion, LargeInputIsDeterministicAcrossBlocks) {
    const LabelSet set = Small();
    std::vector<int32_t> gt(300000), pred(300000);
    uint32_t x = 12345;
    for (size_t i = 0; i < gt.size(); ++i) {
        x = x * 1664525u + 1013904223u;
        gt[i] = static_cast<int32_t>((x >> 8) % 10);
        pred[i] = static_cast<int32_t>((x >> 20) % 10);
    }
    const ConfusionMatrix m = Accumulate(gt, pred, set);
    std::vector<int64_t> expect(m.counts.size(), 0);
    int64_t ignored = 0;
    for (size_t i = 0; i < gt.size(); ++i) {
        if (gt[i] < 1 || gt[i] > 4) {
            ++ignored;
            continue;
        }
        const int col = pred[i] >= 1 && pred[i] <= 4 ? pred[i] - 1 : 4;
        ++expect[static_cast<size_t>(gt[i] - 1) * 6 + static_cast<size_t>(col)];
    }
    EXPECT_EQ(m.counts, expect);
    EXPECT_EQ(m.ignored, ignored);
}

TEST(Convention, ParsesNames) {
    EXPECT_EQ(ParseConvention("scannet"), Convention::kScanNet);
    EXPECT_EQ(ParseConvention("openscene"), Convention::kOpenScene);
    EXPECT_THROW(ParseConvention("nyu"), core::ConfigError);
}

}  // namespace
}  // namespace utto::eval

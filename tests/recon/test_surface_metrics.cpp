// Accuracy / completeness / F-score on hand-made surfaces with known distances.
#include <gtest/gtest.h>

#include "utto/recon/surface_metrics.hpp"

using namespace utto::recon;

namespace {

utto::core::Scene Square(float z, float size) {
    utto::core::Scene s;
    s.positions.resize(4, 3);
    s.positions << 0, 0, z, size, 0, z, size, size, z, 0, size, z;
    s.faces.resize(2, 3);
    s.faces << 0, 1, 2, 0, 2, 3;
    return s;
}

}  // namespace

TEST(SurfaceMetrics, ParallelPlanesThreeCentimetresApart) {
    SurfaceMetricsConfig cfg;
    cfg.sample_spacing = 0.01;
    const SurfaceMetrics m = CompareSurfaces(Square(0.03f, 1.0f), Square(0.0f, 1.0f), cfg);
    EXPECT_NEAR(m.accuracy_mean, 0.03, 2e-3);  // within a sample spacing of 3 cm
    EXPECT_NEAR(m.completeness_median, 0.03, 2e-3);
    ASSERT_EQ(m.scores.size(), 3u);
    EXPECT_DOUBLE_EQ(m.scores[0].fscore, 0.0);  // 1 cm
    EXPECT_DOUBLE_EQ(m.scores[1].fscore, 0.0);  // 2 cm
    EXPECT_DOUBLE_EQ(m.scores[2].fscore, 1.0);  // 5 cm
}

TEST(SurfaceMetrics, HalfCoverageGivesHalfRecall) {
    SurfaceMetricsConfig cfg;
    cfg.sample_spacing = 0.005;
    utto::core::Scene half = Square(0.0f, 1.0f);
    half.positions(1, 0) = 0.5f;
    half.positions(2, 0) = 0.5f;  // covers x in [0, 0.5]
    const SurfaceMetrics m = CompareSurfaces(half, Square(0.0f, 1.0f), cfg);
    EXPECT_NEAR(m.scores[2].precision, 1.0, 1e-9);
    EXPECT_NEAR(m.scores[2].recall, 0.5 + 0.05,
                0.02);  // reference points within 5 cm of x = 0.5 count
    EXPECT_NEAR(m.scores[2].fscore, 2 * 0.55 / 1.55, 0.02);
}

// Nearest-vertex transfer against brute force.
#include <gtest/gtest.h>

#include <random>

#include "utto/core/error.hpp"
#include "utto/eval/confusion.hpp"
#include "utto/eval/transfer.hpp"

namespace utto::eval {
namespace {

core::Points3f RandomPoints(std::mt19937& rng, int n, float extent) {
    std::uniform_real_distribution<float> u(0.0f, extent);
    core::Points3f p(n, 3);
    for (int i = 0; i < n; ++i) {
        for (int c = 0; c < 3; ++c) p(i, c) = u(rng);
    }
    return p;
}

TEST(Transfer, MatchesBruteForceNearestNeighbour) {
    std::mt19937 rng(5);
    const core::Points3f source = RandomPoints(rng, 3000, 2.0f);
    const core::Points3f reference = RandomPoints(rng, 2000, 2.2f);  // some references lie outside
    std::vector<int32_t> labels(3000);
    for (int i = 0; i < 3000; ++i)
        labels[static_cast<size_t>(i)] = i;  // label = index: reveals the match
    TransferOptions options;
    options.max_distance = 0.0;  // no cap
    TransferSummary summary;
    const auto out = TransferLabels(reference, source, labels, options, &summary);
    double sum = 0.0;
    for (int q = 0; q < reference.rows(); ++q) {
        int best = -1;
        float best_d2 = 0.0f;
        for (int s = 0; s < source.rows(); ++s) {
            const float d2 = (reference.row(q) - source.row(s)).squaredNorm();
            if (best < 0 || d2 < best_d2) best = s, best_d2 = d2;
        }
        const float got_d2 =
            (reference.row(q) - source.row(out[static_cast<size_t>(q)])).squaredNorm();
        // the brute-force nearest vertex, or another one exactly as near (a tie)
        EXPECT_TRUE(out[static_cast<size_t>(q)] == best || got_d2 == best_d2) << q;
        sum += std::sqrt(static_cast<double>(best_d2));
    }
    EXPECT_EQ(summary.missed, 0);
    EXPECT_NEAR(summary.mean_distance, sum / reference.rows(), 1e-6);
}

TEST(Transfer, DistanceCapGivesMisses) {
    std::mt19937 rng(6);
    const core::Points3f source = RandomPoints(rng, 500, 1.0f);
    core::Points3f reference = RandomPoints(rng, 400, 1.0f);
    reference.row(0) << 10.0f, 10.0f, 10.0f;  // far from everything
    std::vector<int32_t> labels(500, 7);
    TransferOptions options;
    options.max_distance = 0.05;
    TransferSummary summary;
    const auto out = TransferLabels(reference, source, labels, options, &summary);
    int64_t expected_missed = 0;
    for (int q = 0; q < reference.rows(); ++q) {
        float best = 1e30f;
        for (int s = 0; s < source.rows(); ++s)
            best = std::min(best, (reference.row(q) - source.row(s)).squaredNorm());
        const bool miss = std::sqrt(best) > 0.05f;
        expected_missed += miss;
        EXPECT_EQ(out[static_cast<size_t>(q)], miss ? kMissLabel : 7) << q;
    }
    EXPECT_EQ(out[0], kMissLabel);
    EXPECT_EQ(summary.missed, expected_missed);
    EXPECT_GT(expected_missed, 1);
    EXPECT_LE(summary.max_distance, 0.05 + 1e-6);
}

TEST(Transfer, IdenticalVertexSetsKeepTheirLabels) {
    std::mt19937 rng(7);
    const core::Points3f p = RandomPoints(rng, 1000, 1.0f);
    std::vector<int32_t> labels(1000);
    for (size_t i = 0; i < labels.size(); ++i) labels[i] = static_cast<int32_t>(i % 13);
    const auto out = TransferLabels(p, p, labels, {});
    EXPECT_EQ(out, labels);
}

TEST(Transfer, RejectsBadInput) {
    const core::Points3f p = core::Points3f::Zero(3, 3);
    const std::vector<int32_t> two = {1, 2};
    EXPECT_THROW(TransferLabels(p, p, two, {}), core::Error);
    TransferOptions bad;
    bad.max_distance = -1.0;
    EXPECT_THROW(bad.Validate(), core::ConfigError);
    const core::Points3f empty(0, 3);
    EXPECT_THROW(TransferLabels(p, empty, std::vector<int32_t>{}, {}), core::Error);
}

}  // namespace
}  // namespace utto::eval

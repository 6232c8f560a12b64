// Nearest-vertex transfer against brute force.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>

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

/// Brute force under the documented rule: the nearest within the (inclusive) cap; kMissLabel
/// beyond it. Returns the squared distance of the match (or +inf for a miss) in *d2.
int32_t BruteNearest(const core::Points3f& source, const Eigen::RowVector3f& q, double cap,
                     float* d2) {
    int32_t best = kMissLabel;
    float best_d2 = cap > 0.0 ? static_cast<float>(cap * cap) : std::numeric_limits<float>::max();
    for (int s = 0; s < source.rows(); ++s) {
        const float e = (q - source.row(s)).squaredNorm();
        if (e < best_d2 || (e == best_d2 && best == kMissLabel)) best = s, best_d2 = e;
    }
    *d2 = best == kMissLabel ? std::numeric_limits<float>::infinity() : best_d2;
    return best;
}

/// Points of a shape that a uniform grid handles badly or specially.
core::Points3f Shaped(std::mt19937& rng, const std::string& shape, int n) {
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    core::Points3f p(n, 3);
    for (int i = 0; i < n; ++i) {
        const float a = u(rng), b = u(rng), c = u(rng);
        if (shape == "plane") p.row(i) << 3 * a, 2 * b, 0.5f;  // one flat axis
        if (shape == "line") p.row(i) << 4 * a, 0.1f, 0.2f;    // two flat axes
        if (shape == "clusters") {                             // dense blobs far apart
            const float cx = i % 2 == 0 ? 0.0f : 7.0f;
            p.row(i) << cx + 0.05f * a, 0.05f * b, 0.05f * c;
        }
        if (shape == "shell") {  // the surface of a box, as a room scan
            const int f = i % 3;
            p.row(i) << (f == 0 ? (i % 2) * 5.0f : 5 * a), (f == 1 ? (i % 2) * 4.0f : 4 * b),
                (f == 2 ? (i % 2) * 3.0f : 3 * c);
        }
    }
    return p;
}

TEST(Transfer, MatchesBruteForceOnShapesAndCaps) {
    for (const std::string shape : {"plane", "line", "clusters", "shell"}) {
        std::mt19937 rng(11);
        const core::Points3f source = Shaped(rng, shape, 4000);
        core::Points3f reference = Shaped(rng, shape, 1500);
        std::normal_distribution<float> jitter(0.0f, 0.03f);
        for (int q = 0; q < reference.rows(); ++q) {
            for (int c = 0; c < 3; ++c) reference(q, c) += jitter(rng);
        }
        reference.row(0) << 30.0f, -20.0f, 9.0f;  // far outside everything
        reference.row(1) << 3.5f, 0.02f, 0.02f;   // between the clusters
        std::vector<int32_t> labels(4000);
        for (int i = 0; i < 4000; ++i) labels[static_cast<size_t>(i)] = i;
        for (const double cap : {0.0, 0.01, 0.05, 0.3}) {
            TransferOptions options;
            options.max_distance = cap;
            const auto out = TransferLabels(reference, source, labels, options);
            for (int q = 0; q < reference.rows(); ++q) {
                float best_d2 = 0.0f;
                const int32_t best = BruteNearest(source, reference.row(q), cap, &best_d2);
                const int32_t got = out[static_cast<size_t>(q)];
                if (cap > 0.0 && std::abs(std::sqrt(best_d2) - cap) < 1e-6) continue;  // at the cap
                if (best == kMissLabel) {
                    EXPECT_EQ(got, kMissLabel) << shape << " cap " << cap << " query " << q;
                    continue;
                }
                ASSERT_NE(got, kMissLabel) << shape << " cap " << cap << " query " << q;
                const float got_d2 = (reference.row(q) - source.row(got)).squaredNorm();
                EXPECT_TRUE(got == best || got_d2 <= best_d2 * (1.0f + 1e-6f))
                    << shape << " cap " << cap << " query " << q << ": got " << got << " at "
                    << got_d2 << ", nearest " << best << " at " << best_d2;
            }
        }
    }
}

TEST(Transfer, TiesGoToTheSmallestSourceIndex) {
    // Duplicated source vertices (labels 0..5 at three positions, shuffled) and a query exactly
    // midway between two distinct vertices: every distance below is exact in float.
    core::Points3f source(6, 3);
    source << 1, 0, 0,  //
        0, 0, 0,        //
        0.5, 0, 0,      //
        0, 0, 0,        //
        1, 0, 0,        //
        0.5, 0, 0;
    const std::vector<int32_t> labels = {0, 1, 2, 3, 4, 5};
    core::Points3f reference(4, 3);
    reference << 0, 0, 0,  // on vertices 1 and 3
        1, 0, 0,           // on 0 and 4
        0.25, 0, 0,        // 0.25 from 1, 3 (x = 0) and from 2, 5 (x = 0.5)
        0.75, 0, 0;        // 0.25 from 2, 5 and from 0, 4
    for (const double cap : {0.0, 0.05, 0.25, 2.0}) {
        TransferOptions options;
        options.max_distance = cap;
        const auto out = TransferLabels(reference, source, labels, options);
        EXPECT_EQ(out[0], 1) << cap;
        EXPECT_EQ(out[1], 0) << cap;
        EXPECT_EQ(out[2], cap == 0.05 ? kMissLabel : 1) << cap;
        EXPECT_EQ(out[3], cap == 0.05 ? kMissLabel : 0) << cap;
    }
}

TEST(Transfer, AVertexExactlyAtTheCapIsKept) {
    core::Points3f source(1, 3);
    source << 0, 0, 0;
    core::Points3f reference(2, 3);
    reference << 0.25, 0, 0,  // 0.25 m: 0.0625 in float and in double, exactly the cap squared
        std::nextafter(0.25f, 1.0f), 0, 0;
    TransferOptions options;
    options.max_distance = 0.25;
    TransferSummary summary;
    const auto out = TransferLabels(reference, source, std::vector<int32_t>{9}, options, &summary);
    EXPECT_EQ(out[0], 9);
    EXPECT_EQ(out[1], kMissLabel);
    EXPECT_EQ(summary.missed, 1);
    EXPECT_DOUBLE_EQ(summary.max_distance, 0.25);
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

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <string>

#include "grid_knn.hpp"
#include "utto/core/error.hpp"
#include "utto/core/knn.hpp"

namespace utto {
namespace {

std::vector<float> RandomPoints(int64_t n, int dim, uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    std::vector<float> p(static_cast<size_t>(n * dim));
    for (float& x : p) x = u(rng);
    return p;
}

float Dist2(const float* a, const float* b, int dim) {
    float s = 0;
    for (int d = 0; d < dim; ++d) s += (a[d] - b[d]) * (a[d] - b[d]);
    return s;
}

TEST(Knn, SelfKnnMatchesBruteForce) {
    for (int dim : {3, 8}) {
        const int64_t n = 700;
        const int k = 10;
        const auto pts = RandomPoints(n, dim, 11u + static_cast<uint32_t>(dim));
        const core::KnnLists knn = core::KnnSelf(pts.data(), n, dim, k);
        for (int64_t i = 0; i < n; ++i) {
            std::vector<std::pair<float, int32_t>> all;
            for (int64_t j = 0; j < n; ++j) {
                if (j != i)
                    all.emplace_back(Dist2(&pts[static_cast<size_t>(i * dim)],
                                           &pts[static_cast<size_t>(j * dim)], dim),
                                     static_cast<int32_t>(j));
            }
            std::sort(all.begin(), all.end());
            for (int j = 0; j < k; ++j) {
                EXPECT_EQ(knn.index[static_cast<size_t>(i * k + j)],
                          all[static_cast<size_t>(j)].second)
                    << "query " << i;
                EXPECT_NEAR(knn.sqdist[static_cast<size_t>(i * k + j)],
                            all[static_cast<size_t>(j)].first, 1e-5f);
            }
        }
    }
}

/// Points on a few tight clusters and a sparse background, so that the grid answers most queries
/// from its cells and hands the sparse ones to the tree.
std::vector<float> ClusteredPoints(int64_t n, int dim, uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    std::normal_distribution<float> g01;
    std::vector<float> centres(static_cast<size_t>(6 * dim));
    for (float& c : centres) c = 5.0f * u(rng);
    std::vector<float> p(static_cast<size_t>(n * dim));
    for (int64_t i = 0; i < n; ++i) {
        const bool background = i % 10 == 0;
        for (int d = 0; d < dim; ++d) {
            p[static_cast<size_t>(i * dim + d)] =
                background ? 6.0f * u(rng)
                           : centres[static_cast<size_t>((i % 6) * dim + d)] + 0.05f * g01(rng);
        }
    }
    for (int d = 0; d < dim; ++d)
        p[static_cast<size_t>(7 * dim + d)] =
            p[static_cast<size_t>(3 * dim + d)];  // a duplicate point
    return p;
}

TEST(Knn, GridPathMatchesBruteForceOnClusteredData) {
    for (int dim : {2, 3, 4}) {
        const int64_t n = 6000;
        const int k = dim == 4 ? 31 : 10;
        const auto pts = ClusteredPoints(n, dim, 40u + static_cast<uint32_t>(dim));
        const core::KnnLists knn = core::KnnSelf(pts.data(), n, dim, k);
        // KnnSelf takes the grid path here: the grid itself must accept the data and agree.
        const core::KdTree tree(pts.data(), n, dim);
        core::KnnLists grid;
        grid.num_queries = n;
        grid.k = k;
        grid.index.assign(static_cast<size_t>(n * k), -1);
        grid.sqdist.assign(grid.index.size(), 0.0f);
        ASSERT_TRUE(core::detail::GridKnnSelf(pts.data(), n, dim, k, tree, &grid));
        EXPECT_EQ(grid.index, knn.index);
        for (int64_t i = 0; i < n; i += 7) {
            std::vector<std::pair<float, int32_t>> all;
            for (int64_t j = 0; j < n; ++j) {
                if (j != i)
                    all.emplace_back(Dist2(&pts[static_cast<size_t>(i * dim)],
                                           &pts[static_cast<size_t>(j * dim)], dim),
                                     static_cast<int32_t>(j));
            }
            std::sort(all.begin(), all.end());
            for (int j = 0; j < k; ++j) {
                // The same distances in order; indices agree except where two distances tie.
                ASSERT_NEAR(knn.sqdist[static_cast<size_t>(i * k + j)],
                            all[static_cast<size_t>(j)].first,
                            1e-6f * std::max(1.0f, all[static_cast<size_t>(j)].first))
                    << "dim " << dim << " query " << i;
                if (all[static_cast<size_t>(j)].first != all[static_cast<size_t>(j) + 1].first) {
                    EXPECT_EQ(knn.index[static_cast<size_t>(i * k + j)],
                              all[static_cast<size_t>(j)].second)
                        << "dim " << dim << " query " << i;
                }
            }
        }
        EXPECT_EQ(knn.index[static_cast<size_t>(3 * k)], 7)
            << "the duplicate is the nearest neighbour";
        EXPECT_EQ(knn.sqdist[static_cast<size_t>(3 * k)], 0.0f);
    }
}

TEST(Knn, ATreeBuiltOnceServesSeveralSearches) {
    const int64_t n = 6000;
    const auto pts = ClusteredPoints(n, 3, 43u);
    const core::KdTree tree(pts.data(), n, 3);
    for (const int k : {8, 16}) {
        const core::KnnLists own = core::KnnSelf(pts.data(), n, 3, k),
                             shared = core::KnnSelf(pts.data(), n, 3, k, tree);
        EXPECT_EQ(shared.index, own.index) << k;
        EXPECT_EQ(shared.sqdist, own.sqdist) << k;
    }
    // A tree of other points is refused, naming both sizes.
    const core::KdTree smaller(pts.data(), n - 1, 3);
    try {
        (void)core::KnnSelf(pts.data(), n, 3, 8, smaller);
        FAIL() << "expected Error";
    } catch (const core::Error& e) {
        EXPECT_NE(std::string(e.what()).find("5999"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("6000"), std::string::npos) << e.what();
    }
}

TEST(Knn, RadiusMatchesBruteForce) {
    const int64_t n = 2000;
    const auto pts = RandomPoints(n, 3, 5);
    const core::KdTree tree(pts.data(), n, 3);
    const float q[3] = {0.1f, -0.2f, 0.3f};
    std::vector<int32_t> idx;
    std::vector<float> d2;
    tree.Radius(q, 0.3f, &idx, &d2);
    std::vector<int32_t> brute;
    for (int64_t j = 0; j < n; ++j) {
        if (Dist2(q, &pts[static_cast<size_t>(j * 3)], 3) <= 0.09f)
            brute.push_back(static_cast<int32_t>(j));
    }
    std::sort(idx.begin(), idx.end());
    EXPECT_EQ(idx, brute);
    EXPECT_GT(brute.size(), 10u);
}

TEST(Knn, FewerPointsThanK) {
    const auto pts = RandomPoints(3, 3, 1);
    const core::KnnLists knn = core::KnnSelf(pts.data(), 3, 3, 5);
    for (int64_t i = 0; i < 3; ++i) {
        EXPECT_GE(knn.index[static_cast<size_t>(i * 5)], 0);
        EXPECT_GE(knn.index[static_cast<size_t>(i * 5 + 1)], 0);
        EXPECT_EQ(knn.index[static_cast<size_t>(i * 5 + 2)], -1);
    }
}

}  // namespace
}  // namespace utto

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>

#include "utto/core/error.hpp"
#include "utto/core/graph.hpp"

namespace utto {
namespace {

core::Points3f RandomPositions(int64_t n, uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    core::Points3f p(n, 3);
    for (int64_t i = 0; i < n; ++i) p.row(i) << u(rng), u(rng), u(rng);
    return p;
}

float Weight(const core::SparseGraph& g, int64_t i, int32_t j) {
    for (int64_t e = g.row_ptr[static_cast<size_t>(i)]; e < g.row_ptr[static_cast<size_t>(i) + 1];
         ++e) {
        if (g.col[static_cast<size_t>(e)] == j) return g.weight[static_cast<size_t>(e)];
    }
    return -1.0f;
}

TEST(Graph, GeometricGraphIsSymmetricUnionWithTheStatedAffinity) {
    const int64_t n = 400;
    const core::Points3f p = RandomPositions(n, 3);
    core::Points3f normals(n, 3);
    std::mt19937 rng(9);
    std::normal_distribution<float> g01;
    for (int64_t i = 0; i < n; ++i) {
        normals.row(i) << g01(rng), g01(rng), std::abs(g01(rng)) + 1.0f;
        normals.row(i).normalize();
    }
    core::GeometricGraphOptions opt;
    opt.k = 6;
    opt.plane = 0.0;  // the METHOD formula alone; the tangent-plane factor is checked below
    const core::SparseGraph g = core::BuildGeometricGraph(p, normals, core::Faces3i(), opt);
    opt.plane = 0.5;
    const core::SparseGraph gp = core::BuildGeometricGraph(p, normals, core::Faces3i(), opt);
    const core::KnnLists knn = core::KnnSelf(p.data(), n, 3, 6);
    EXPECT_NEAR(g.sigma, core::MedianNeighbourDistance(knn), 1e-12);
    ASSERT_EQ(gp.col, g.col);
    std::set<std::pair<int, int>> expected;
    for (int64_t i = 0; i < n; ++i) {
        for (int j = 0; j < 6; ++j) {
            const int nb = knn.index[static_cast<size_t>(i * 6 + j)];
            expected.insert({static_cast<int>(i), nb});
            expected.insert({nb, static_cast<int>(i)});
        }
    }
    EXPECT_EQ(static_cast<size_t>(g.col.size()), expected.size());
    for (const auto& [i, j] : expected) {
        const float w = Weight(g, i, j);
        ASSERT_GE(w, 0.0f) << i << "-" << j << " missing";
        const double d2 = (p.row(i) - p.row(j)).squaredNorm();
        const double want = std::exp(-d2 / (g.sigma * g.sigma)) *
                            std::max(0.0f, normals.row(i).dot(normals.row(j)));
        EXPECT_NEAR(w, want, 1e-6);
        EXPECT_EQ(w, Weight(g, j, i));
        // Times exp(-((n_i . d)^2 + (n_j . d)^2) / (0.5 sigma)^2), d = p_j - p_i.
        const Eigen::RowVector3f d = p.row(j) - p.row(i);
        const double a = normals.row(i).dot(d), b = normals.row(j).dot(d);
        const double t = 0.5 * g.sigma;
        EXPECT_NEAR(Weight(gp, i, j), want * std::exp(-(a * a + b * b) / (t * t)), 1e-6);
        EXPECT_NEAR(Weight(gp, i, j), Weight(gp, j, i), 1e-7);
    }
}

TEST(Graph, TangentPlaneFactorSeparatesStackedParallelSurfaces) {
    // Two horizontal 10 cm grids 4 cm apart (a shelf board over another, seen at 10 cm spacing):
    // with normals up everywhere the normal factor is 1 across the gap; the plane factor cuts the
    // cross edges to exp(-2 (0.04 / (0.5 sigma))^2) while in-plane edges keep their affinity.
    core::Points3f p(2 * 36, 3), nrm(2 * 36, 3);
    for (int layer = 0; layer < 2; ++layer) {
        for (int i = 0; i < 36; ++i) {
            const int r = layer * 36 + i;
            p.row(r) << 0.1f * static_cast<float>(i % 6), 0.1f * static_cast<float>(i / 6),
                0.04f * static_cast<float>(layer);
            nrm.row(r) << 0.0f, 0.0f, 1.0f;
        }
    }
    core::GeometricGraphOptions opt;
    opt.k = 6;
    opt.sigma = 0.1;
    opt.plane = 0.0;
    const core::SparseGraph plain = core::BuildGeometricGraph(p, nrm, core::Faces3i(), opt);
    opt.plane = 0.5;
    const core::SparseGraph cut = core::BuildGeometricGraph(p, nrm, core::Faces3i(), opt);
    const double cross = std::exp(-2.0 * std::pow(0.04 / 0.05, 2));
    int cross_edges = 0;
    for (int i = 0; i < 72; ++i) {
        for (int64_t e = plain.row_ptr[static_cast<size_t>(i)];
             e < plain.row_ptr[static_cast<size_t>(i) + 1]; ++e) {
            const int j = plain.col[static_cast<size_t>(e)];
            const bool across = (i < 36) != (j < 36);
            cross_edges += across ? 1 : 0;
            const double want = plain.weight[static_cast<size_t>(e)] * (across ? cross : 1.0);
            EXPECT_NEAR(cut.weight[static_cast<size_t>(e)], want, 1e-6) << i << "-" << j;
        }
    }
    EXPECT_GT(cross_edges, 0);  // the 4 cm gap is inside the 6-NN at 10 cm spacing
}

TEST(Graph, MeshEdgeGraph) {
    core::Points3f p(4, 3);
    p << 0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0;
    core::Faces3i f(2, 3);
    f << 0, 1, 2, 1, 3, 2;
    core::GeometricGraphOptions opt;
    opt.source = core::GeometricGraphSource::kMeshEdges;
    const core::SparseGraph g = core::BuildGeometricGraph(p, core::Points3f(), f, opt);
    EXPECT_EQ(g.NumEdges(), 5);  // 6 half-edges, the diagonal 1-2 shared
    EXPECT_LT(Weight(g, 0, 3), 0.0f);
    EXPECT_NEAR(g.sigma, 1.0, 1e-9);  // median edge length (four of length 1, one sqrt 2)
}

TEST(Graph, FeatureGraphExactInLowDimensionsAndSkipsUnseenVertices) {
    const int64_t n = 300;
    const core::Points3f p = RandomPositions(n, 4);
    core::MatrixXfR phi = core::MatrixXfR::Random(n, 6);
    for (int64_t i = 0; i < n; i += 10) phi.row(i).setZero();  // unseen
    core::FeatureGraphOptions opt;
    opt.k = 5;
    opt.search_dims = 6;  // e <= search_dims: the search is exact
    const core::SparseGraph g = core::BuildFeatureGraph(phi, p, opt);
    for (int64_t i = 0; i < n; i += 10)
        EXPECT_EQ(g.row_ptr[static_cast<size_t>(i) + 1], g.row_ptr[static_cast<size_t>(i)]);
    // Vertex 1's brute-force 5 nearest seen vertices are all neighbours.
    std::vector<std::pair<float, int32_t>> all;
    for (int64_t j = 0; j < n; ++j) {
        if (j != 1 && j % 10 != 0)
            all.emplace_back((phi.row(1) - phi.row(j)).squaredNorm(), static_cast<int32_t>(j));
    }
    std::sort(all.begin(), all.end());
    for (int t = 0; t < 5; ++t) {
        const float w = Weight(g, 1, all[static_cast<size_t>(t)].second);
        EXPECT_NEAR(w, std::exp(-all[static_cast<size_t>(t)].first / (g.sigma * g.sigma)), 1e-6);
    }
}

TEST(Graph, ApproximateFeatureKnnRecallOnClusteredData) {
    // 64-D features on a few clusters: the PCA search with re-ranking must find most true
    // neighbours.
    const int64_t n = 3000;
    const int e = 64;
    std::mt19937 rng(2);
    std::normal_distribution<float> g01;
    core::MatrixXfR centers(12, e);
    for (int64_t i = 0; i < centers.size(); ++i) centers.data()[i] = 3.0f * g01(rng);
    core::MatrixXfR phi(n, e);
    for (int64_t i = 0; i < n; ++i) {
        phi.row(i) = centers.row(i % 12);
        for (int d = 0; d < e; ++d) phi(i, d) += 0.3f * g01(rng);
    }
    core::FeatureGraphOptions opt;
    opt.k = 10;
    const core::SparseGraph g = core::BuildFeatureGraph(phi, RandomPositions(n, 1), opt);
    // Found neighbours must be as close as the exact ones (within 15% on average) and from the same
    // cluster.
    double found_d = 0, exact_d = 0;
    int same = 0, found = 0;
    for (int64_t i = 0; i < n; i += 97) {
        std::vector<float> all;
        for (int64_t j = 0; j < n; ++j)
            if (j != i) all.push_back((phi.row(i) - phi.row(j)).norm());
        std::sort(all.begin(), all.end());
        for (int t = 0; t < 10; ++t) exact_d += all[static_cast<size_t>(t)];
        int row_found = 0;
        for (int64_t q = g.row_ptr[static_cast<size_t>(i)];
             q < g.row_ptr[static_cast<size_t>(i) + 1]; ++q) {
            const int32_t j = g.col[static_cast<size_t>(q)];
            const float dist = (phi.row(i) - phi.row(j)).norm();
            same += (j % 12 == i % 12) ? 1 : 0;
            ++found;
            if (row_found < 10) {
                found_d += dist;
                ++row_found;
            }
        }
    }
    EXPECT_GT(static_cast<double>(same) / found, 0.99);
    EXPECT_LT(found_d / exact_d, 1.15) << "approximate neighbours are too far";
}

TEST(Graph, FeatureGraphRadiusRestriction) {
    const int64_t n = 500;
    const core::Points3f p = RandomPositions(n, 8);
    const core::MatrixXfR phi = core::MatrixXfR::Random(n, 4);
    core::FeatureGraphOptions opt;
    opt.k = 5;
    opt.radius = 0.2;
    const core::SparseGraph g = core::BuildFeatureGraph(phi, p, opt);
    ASSERT_GT(g.NumEdges(), 0);
    for (int64_t i = 0; i < n; ++i) {
        for (int64_t e = g.row_ptr[static_cast<size_t>(i)];
             e < g.row_ptr[static_cast<size_t>(i) + 1]; ++e) {
            EXPECT_LE((p.row(i) - p.row(g.col[static_cast<size_t>(e)])).norm(), 0.2f + 1e-6f);
        }
    }
}

TEST(Graph, FeatureBandwidthComesFromDifferingPairsWhenMostAreCopies) {
    // Features constant over groups of 20 vertices (as a patch grid read by nearest patch gives):
    // every vertex's 10 nearest in phi are copies, so the median distance is 0; sigma_s must come
    // from the pairs that differ, not collapse.
    const int64_t n = 400;
    core::MatrixXfR phi(n, 2);
    for (int64_t i = 0; i < n; ++i) phi.row(i) << float(i / 20), 0.5f * float(i / 20);
    const core::Points3f p = RandomPositions(n, 4);
    core::FeatureGraphOptions opt;
    opt.k = 30;
    const core::SparseGraph g = core::BuildFeatureGraph(phi, p, opt);
    EXPECT_GT(g.sigma, 0.5);  // neighbouring groups are sqrt(1.25) = 1.12 apart
    EXPECT_LT(g.sigma, 3.0);
    int64_t across = 0;  // edges between groups keep a usable weight
    for (int64_t i = 0; i < n; ++i) {
        for (int64_t e = g.row_ptr[static_cast<size_t>(i)];
             e < g.row_ptr[static_cast<size_t>(i) + 1]; ++e) {
            if (g.col[static_cast<size_t>(e)] / 20 != i / 20 &&
                g.weight[static_cast<size_t>(e)] > 0.1f)
                ++across;
        }
    }
    EXPECT_GT(across, 0);
}

TEST(Graph, EstimatedNormalsOfAPlane) {
    const int64_t n = 500;
    core::Points3f p = RandomPositions(n, 6);
    p.col(2).setConstant(0.5f);
    bool oriented = false;
    const core::Points3f nrm = core::EstimateNormals(p, core::Faces3i(), 8, &oriented);
    EXPECT_TRUE(oriented);  // towards free space: above a lone plane, up
    for (int64_t i = 0; i < n; ++i) EXPECT_NEAR(nrm(i, 2), 1.0f, 1e-4f);
    core::Faces3i f(1, 3);
    f << 0, 1, 2;
    const core::Points3f fn = core::EstimateNormals(p, f, 8, &oriented);
    EXPECT_TRUE(oriented);
    EXPECT_NEAR(std::abs(fn(0, 2)), 1.0f, 1e-5f);
}

TEST(Graph, UncertaintyGateScalesEachEdgeByItsLessConfidentEnd) {
    // A k-NN graph on random points, gated by random weights: every affinity times
    // 1 - min(w_i, w_j), the same from both ends; "none" leaves it as built.
    const core::Points3f p = RandomPositions(300, 5);
    core::GeometricGraphOptions o;
    o.k = 6;
    const core::SparseGraph built = core::BuildGeometricGraph(p, core::Points3f(), {}, o);
    std::mt19937 rng(8);
    std::uniform_real_distribution<float> u(0.05f, 1.0f);
    std::vector<float> w(300);
    for (float& x : w) x = u(rng);
    w[0] = 1.0f;  // a fully confident vertex: its edges to other confident ones vanish
    w[1] = 1.0f;
    core::SparseGraph gated = built;
    core::GateEdges(gated, w, core::EdgeGate::kUncertain);
    ASSERT_EQ(gated.col, built.col);
    for (int64_t i = 0; i < 300; ++i) {
        for (int64_t e = built.row_ptr[static_cast<size_t>(i)];
             e < built.row_ptr[static_cast<size_t>(i) + 1]; ++e) {
            const int32_t j = built.col[static_cast<size_t>(e)];
            const float want =
                built.weight[static_cast<size_t>(e)] *
                (1.0f - std::min(w[static_cast<size_t>(i)], w[static_cast<size_t>(j)]));
            EXPECT_FLOAT_EQ(gated.weight[static_cast<size_t>(e)], want);
            EXPECT_FLOAT_EQ(Weight(gated, j, static_cast<int32_t>(i)), want);  // still symmetric
            EXPECT_GE(gated.weight[static_cast<size_t>(e)], 0.0f);
        }
    }
    core::SparseGraph same = built;
    core::GateEdges(same, w, core::EdgeGate::kNone);
    EXPECT_EQ(same.weight, built.weight);
    std::vector<float> short_w(299, 0.5f);
    EXPECT_THROW(core::GateEdges(same, short_w, core::EdgeGate::kUncertain), core::Error);
    EXPECT_EQ(core::ParseEdgeGate("uncertain"), core::EdgeGate::kUncertain);
    EXPECT_EQ(core::ParseEdgeGate("none"), core::EdgeGate::kNone);
    EXPECT_THROW((void)core::ParseEdgeGate("soft"), core::ConfigError);
}

}  // namespace
}  // namespace utto

// Vertex clustering against brute force: the cell is the smallest that fits the budget, each
// group keeps the member nearest its mean, faces are remapped without degenerate ones.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <set>
#include <tuple>

#include "utto/core/error.hpp"
#include "utto/view/decimate.hpp"

namespace utto::view {
namespace {

/// A k x k grid of unit squares (two triangles each) in the plane z = 0.
void Grid(int k, core::Points3f* p, core::Faces3i* f) {
    p->resize(k * k, 3);
    for (int i = 0; i < k; ++i)
        for (int j = 0; j < k; ++j)
            p->row(i * k + j) << static_cast<float>(i), static_cast<float>(j), 0.0f;
    f->resize(2 * (k - 1) * (k - 1), 3);
    int t = 0;
    for (int i = 0; i + 1 < k; ++i) {
        for (int j = 0; j + 1 < k; ++j) {
            const int a = i * k + j;
            f->row(t++) << a, a + k, a + 1;
            f->row(t++) << a + 1, a + k, a + k + 1;
        }
    }
}

TEST(Decimate, SmallSceneIsKeptWhole) {
    core::Points3f p;
    core::Faces3i f;
    Grid(5, &p, &f);
    const Decimation d = DecimateForPage(p, f, 25);
    EXPECT_EQ(d.cell, 0.0);
    ASSERT_EQ(d.kept.size(), 25u);
    EXPECT_EQ(d.faces, f);
    EXPECT_THROW(DecimateForPage(p, f, 0), core::ConfigError);
}

TEST(Decimate, GroupsMatchBruteForce) {
    core::Points3f p;
    core::Faces3i f;
    Grid(40, &p, &f);
    const int64_t budget = 300;
    const Decimation d = DecimateForPage(p, f, budget);
    ASSERT_GT(d.cell, 0.0);
    ASSERT_LE(static_cast<int64_t>(d.kept.size()), budget);
    EXPECT_GT(d.kept.size(), 150u);  // bisection: a slightly smaller cell would exceed the budget
    EXPECT_TRUE(std::is_sorted(d.kept.begin(), d.kept.end()));

    // Brute force: group every vertex by its cell (from the bounding box corner, here 0).
    std::map<std::tuple<long, long, long>, std::vector<int>> groups;
    for (int v = 0; v < p.rows(); ++v) {
        groups[{std::lround(std::floor(p(v, 0) / d.cell)),
                std::lround(std::floor(p(v, 1) / d.cell)), 0}]
            .push_back(v);
    }
    ASSERT_EQ(groups.size(), d.kept.size());
    std::set<int> expected;
    for (const auto& [key, members] : groups) {
        Eigen::RowVector3d mean = Eigen::RowVector3d::Zero();
        for (const int v : members) mean += p.row(v).cast<double>();
        mean /= static_cast<double>(members.size());
        int best = members.front();
        for (const int v : members) {
            if ((p.row(v).cast<double>() - mean).squaredNorm() <
                (p.row(best).cast<double>() - mean).squaredNorm())
                best = v;
        }
        expected.insert(best);
    }
    EXPECT_EQ(std::set<int>(d.kept.begin(), d.kept.end()), expected);

    std::set<std::array<int, 3>> seen;
    int facing_up = 0;
    for (int t = 0; t < d.faces.rows(); ++t) {
        const int a = d.faces(t, 0), b = d.faces(t, 1), c = d.faces(t, 2);
        for (const int x : {a, b, c}) ASSERT_TRUE(x >= 0 && x < static_cast<int>(d.kept.size()));
        EXPECT_TRUE(a != b && b != c && a != c);
        EXPECT_TRUE(seen.insert({a, b, c}).second) << "repeated triangle";
        // The grid's triangles all face +z; the remapped ones keep their winding.
        const Eigen::Vector3f e1 = (p.row(d.kept[b]) - p.row(d.kept[a])).transpose();
        const Eigen::Vector3f e2 = (p.row(d.kept[c]) - p.row(d.kept[a])).transpose();
        facing_up += e1.cross(e2).z() > 0.0f ? 1 : 0;
    }
    EXPECT_GT(d.faces.rows(), 200);
    EXPECT_GE(facing_up, d.faces.rows() * 99 / 100);
}

TEST(Decimate, PointCloudWithoutFaces) {
    core::Points3f p(1000, 3);
    for (int v = 0; v < 1000; ++v)
        p.row(v) << static_cast<float>(v % 10), static_cast<float>((v / 10) % 10),
            static_cast<float>(v / 100);
    const Decimation d = DecimateForPage(p, core::Faces3i(0, 3), 100);
    EXPECT_LE(d.kept.size(), 100u);
    EXPECT_GE(d.kept.size(), 27u);
    EXPECT_EQ(d.faces.rows(), 0);
}

}  // namespace
}  // namespace utto::view

// utto::ground against analytic maps: a box room with one table block (goal in the standoff ring,
// yaw facing the block, path length against an independent shortest-path oracle), a fenced chair
// that no path reaches, free space against brute force over every sample, the floor level, the
// mask cleaning (strips one cell wide survive, specks do not) and the option checks.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "utto/core/error.hpp"
#include "utto/ground/grounder.hpp"
#include "utto/ground/query.hpp"

namespace utto::ground {
namespace {

constexpr int kWall = 1, kFloor = 2, kChair = 5, kTable = 7, kPicture = 11;

/// A triangle mesh built from axis-aligned boxes and quads, with a label per vertex.
struct MapBuilder {
    core::Scene scene;
    std::vector<int32_t> labels;
    std::vector<Eigen::Vector3f> v;
    std::vector<Eigen::Vector3i> f;

    void Quad(const Eigen::Vector3f& o, const Eigen::Vector3f& a, const Eigen::Vector3f& b,
              int label) {
        const int k = static_cast<int>(v.size());
        for (const Eigen::Vector3f& p :
             {o, Eigen::Vector3f(o + a), Eigen::Vector3f(o + a + b), Eigen::Vector3f(o + b)}) {
            v.push_back(p);
            labels.push_back(label);
        }
        f.emplace_back(k, k + 1, k + 2);
        f.emplace_back(k, k + 2, k + 3);
    }
    void Box(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi, int label) {
        const Eigen::Vector3f d = hi - lo, X(d.x(), 0, 0), Y(0, d.y(), 0), Z(0, 0, d.z());
        Quad(lo, Y, X, label);
        Quad(lo + Z, X, Y, label);
        Quad(lo, X, Z, label);
        Quad(lo + Y, Z, X, label);
        Quad(lo, Z, Y, label);
        Quad(lo + X, Y, Z, label);
    }
    core::Scene Build() {
        core::Scene s;
        s.positions.resize(static_cast<Eigen::Index>(v.size()), 3);
        for (size_t i = 0; i < v.size(); ++i) s.positions.row(static_cast<Eigen::Index>(i)) = v[i];
        s.faces.resize(static_cast<Eigen::Index>(f.size()), 3);
        for (size_t i = 0; i < f.size(); ++i) s.faces.row(static_cast<Eigen::Index>(i)) = f[i];
        return s;
    }
};

/// A 5 x 4 m room, walls 2.5 m high and 0.1 m thick, floor at z = floor_z.
MapBuilder BoxRoom(float floor_z = 0.0f) {
    MapBuilder m;
    const float z = floor_z;
    m.Quad({0, 0, z}, {5, 0, 0}, {0, 4, 0}, kFloor);
    m.Box({-0.1f, -0.1f, z}, {5.1f, 0.0f, z + 2.5f}, kWall);
    m.Box({-0.1f, 4.0f, z}, {5.1f, 4.1f, z + 2.5f}, kWall);
    m.Box({-0.1f, 0.0f, z}, {0.0f, 4.0f, z + 2.5f}, kWall);
    m.Box({5.0f, 0.0f, z}, {5.1f, 4.0f, z + 2.5f}, kWall);
    return m;
}

/// Distance in the floor plane from (x, y) to the rectangle [x0, x1] x [y0, y1].
double RectDistance(double x, double y, double x0, double y0, double x1, double y1) {
    const double dx = std::max({x0 - x, 0.0, x - x1}), dy = std::max({y0 - y, 0.0, y - y1});
    return std::hypot(dx, dy);
}

/// Shortest paths by label correction (sweeps until nothing changes), independent of Dijkstra.
std::vector<double> OraclePaths(const NavigationGrid& g, int64_t start) {
    const GridFrame& f = g.frame;
    std::vector<double> d(static_cast<size_t>(f.Size()), std::numeric_limits<double>::infinity());
    d[static_cast<size_t>(start)] = 0;
    auto free_at = [&](int i, int j) {
        return f.Contains(i, j) && g.free[static_cast<size_t>(f.Index(i, j))] != 0;
    };
    for (bool changed = true; changed;) {
        changed = false;
        for (int j = 0; j < f.height; ++j) {
            for (int i = 0; i < f.width; ++i) {
                if (!free_at(i, j)) continue;
                double best = d[static_cast<size_t>(f.Index(i, j))];
                for (int dj = -1; dj <= 1; ++dj) {
                    for (int di = -1; di <= 1; ++di) {
                        if ((di == 0 && dj == 0) || !free_at(i + di, j + dj)) continue;
                        if (di && dj && !(free_at(i + di, j) && free_at(i, j + dj))) continue;
                        const double step = (di && dj) ? std::sqrt(2.0) * f.cell : f.cell;
                        best =
                            std::min(best, d[static_cast<size_t>(f.Index(i + di, j + dj))] + step);
                    }
                }
                if (best + 1e-12 < d[static_cast<size_t>(f.Index(i, j))]) {
                    d[static_cast<size_t>(f.Index(i, j))] = best;
                    changed = true;
                }
            }
        }
    }
    return d;
}

TEST(Grounder, TableInABoxRoom) {
    MapBuilder m = BoxRoom();
    m.Box({2.0f, 1.5f, 0.0f}, {2.8f, 2.1f, 0.75f}, kTable);  // 0.8 x 0.6 m, 0.75 m high
    const core::Scene map = m.Build();
    GroundOptions o;
    const Eigen::Vector2d start(0.8, 0.8);
    Grounder gr(map, m.labels, {}, o, start);
    EXPECT_NEAR(gr.floor().z, 0.0, 1e-6);
    ASSERT_GE(gr.start().cell, 0);
    EXPECT_LT(gr.start().snapped_m, o.cell);
    const ClassGrounding t = gr.Ground(kTable);
    ASSERT_EQ(t.candidates.size(), 1u);
    const ClassComponent& k = t.mask.kept[0];
    EXPECT_NEAR(k.area_m2, (0.8 + o.cell) * (0.6 + o.cell),
                0.12);  // samples mark half a cell around
    EXPECT_NEAR(k.centroid.x(), 2.4, o.cell);
    EXPECT_NEAR(k.centroid.y(), 1.8, o.cell);
    const Candidate& c = t.candidates[0];
    ASSERT_TRUE(c.goal);
    EXPECT_TRUE(c.reachable) << c.reason;
    // In the standoff ring (cell-centre distances), and the nearest such free cell: the block's
    // footprint plus the robot radius keeps it within two cells of the ring's inner edge.
    EXPECT_GE(c.goal->standoff_m, o.standoff_min - 1e-9);
    EXPECT_LE(c.goal->standoff_m, o.standoff_min + 1.5 * o.cell);
    const double d = RectDistance(c.goal->x, c.goal->y, 2.0, 1.5, 2.8, 2.1);
    EXPECT_GT(d, o.robot_radius);
    EXPECT_LE(d, o.standoff_min + 3 * o.cell);
    // Yaw faces the component's centroid.
    const double want = std::atan2(k.centroid.y() - c.goal->y, k.centroid.x() - c.goal->x);
    EXPECT_NEAR(std::remainder(c.goal->yaw - want, 2 * M_PI), 0.0, 1e-12);
    // Path length against the oracle, and against the octile distance when the box between the
    // two cells is free (no detour needed).
    const std::vector<double> oracle = OraclePaths(gr.grid(), gr.start().cell);
    EXPECT_NEAR(c.path_length, oracle[static_cast<size_t>(c.goal->cell)], 1e-9);
    for (int64_t cell = 0; cell < gr.grid().frame.Size(); ++cell) {
        const double a = gr.path_lengths()[static_cast<size_t>(cell)],
                     b = oracle[static_cast<size_t>(cell)];
        ASSERT_TRUE(std::isinf(a) == std::isinf(b)) << cell;
        if (!std::isinf(a)) {
            ASSERT_NEAR(a, b, 1e-9) << cell;
        }
    }
    const GridFrame& f = gr.grid().frame;
    const int si = static_cast<int>(gr.start().cell % f.width),
              sj = static_cast<int>(gr.start().cell / f.width);
    const int gi = static_cast<int>(c.goal->cell % f.width),
              gj = static_cast<int>(c.goal->cell / f.width);
    bool box_free = true;
    for (int j = std::min(sj, gj); j <= std::max(sj, gj); ++j)
        for (int i = std::min(si, gi); i <= std::max(si, gi); ++i)
            box_free = box_free && gr.grid().free[static_cast<size_t>(f.Index(i, j))];
    if (box_free) {
        const double dx = std::abs(gi - si), dy = std::abs(gj - sj);
        EXPECT_NEAR(c.path_length,
                    (std::max(dx, dy) + (std::sqrt(2.0) - 1) * std::min(dx, dy)) * o.cell, 1e-9);
    }
    // No other class: no candidate; walls are a class too but the query never asks.
    EXPECT_TRUE(gr.Ground(kChair).candidates.empty());
}

TEST(Grounder, FreeCellsKeepTheRobotRadiusFromEveryObstacleSample) {
    MapBuilder m = BoxRoom();
    m.Box({2.0f, 1.5f, 0.0f}, {2.8f, 2.1f, 0.75f}, kTable);
    m.Box({3.7f, 0.4f, 1.0f}, {4.1f, 0.9f, 1.3f}, kTable);  // floating: blocks though off the floor
    m.Box({1.0f, 3.0f, 1.6f}, {1.6f, 3.6f, 1.9f}, kTable);  // above the robot: does not block
    const core::Scene map = m.Build();
    GroundOptions o;
    Grounder gr(map, m.labels, {}, o, std::nullopt);
    const NavigationGrid& g = gr.grid();
    const MapSamples& s = gr.samples();
    std::vector<Eigen::Vector2d> band;  // samples between floor + clearance and the robot height
    for (size_t k = 0; k < s.Size(); ++k) {
        const double dz = s.z[k] - g.floor_z;
        if (dz > o.floor_clearance && dz <= o.robot_height) band.emplace_back(s.x[k], s.y[k]);
    }
    ASSERT_GT(band.size(), 1000u);
    std::sort(band.begin(), band.end(),
              [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() < b.x(); });
    int64_t free = 0;
    bool above_free = false;
    for (int64_t c = 0; c < g.frame.Size(); ++c) {
        if (!g.free[static_cast<size_t>(c)]) continue;
        ++free;
        const Eigen::Vector2d p = g.frame.Center(c);
        // Every band sample within robot_radius in x (the list is sorted by x), checked in full.
        auto it = std::lower_bound(band.begin(), band.end(), p.x() - o.robot_radius - 1e-9,
                                   [](const Eigen::Vector2d& q, double x) { return q.x() < x; });
        for (; it != band.end() && it->x() <= p.x() + o.robot_radius + 1e-9; ++it)
            ASSERT_GT((*it - p).norm(), o.robot_radius) << "cell " << c;
        above_free = above_free || (std::abs(p.x() - 1.3) < 0.1 && std::abs(p.y() - 3.3) < 0.1);
    }
    EXPECT_TRUE(above_free);
    // The free area is at most the exact one (the room less the robot radius from the walls, the
    // table and the floating block: rectangles grown by a disc) and loses at most two cells along
    // the free region's boundary (about 25 m).
    const double area = static_cast<double>(free) * o.cell * o.cell;
    const double r = o.robot_radius;
    auto grown = [&](double w, double h) { return w * h + 2 * (w + h) * r + M_PI * r * r; };
    const double exact = (5 - 2 * r) * (4 - 2 * r) - grown(0.8, 0.6) - grown(0.4, 0.5);
    EXPECT_LE(area, exact + 1e-9);
    EXPECT_GE(area, exact - 25 * 2 * o.cell);
    // The largest free region's start is free and every free cell is reachable from it.
    ASSERT_GE(gr.start().cell, 0);
    for (int64_t c = 0; c < g.frame.Size(); ++c) {
        if (g.free[static_cast<size_t>(c)]) {
            ASSERT_FALSE(std::isinf(gr.path_lengths()[static_cast<size_t>(c)]));
        }
    }
}

TEST(Grounder, FencedChairIsAnEntryWithoutAReachableGoal) {
    MapBuilder m = BoxRoom();
    // A closed pen of 1.2 m walls, 1.8 x 2.2 m inside, a chair in its middle: every free cell
    // outside lies over 1.2 m from the chair.
    m.Box({2.9f, 0.8f, 0.0f}, {4.9f, 0.9f, 1.2f}, kWall);
    m.Box({2.9f, 3.1f, 0.0f}, {4.9f, 3.2f, 1.2f}, kWall);
    m.Box({2.9f, 0.9f, 0.0f}, {3.0f, 3.1f, 1.2f}, kWall);
    m.Box({4.8f, 0.9f, 0.0f}, {4.9f, 3.1f, 1.2f}, kWall);
    m.Box({3.7f, 1.8f, 0.0f}, {4.1f, 2.2f, 0.9f}, kChair);
    const core::Scene map = m.Build();
    Grounder gr(map, m.labels, {}, GroundOptions{}, Eigen::Vector2d(1.0, 1.0));
    const ClassGrounding c = gr.Ground(kChair);
    ASSERT_EQ(c.candidates.size(), 1u);
    ASSERT_TRUE(c.candidates[0].goal);
    EXPECT_FALSE(c.candidates[0].reachable);
    EXPECT_FALSE(c.candidates[0].reason.empty());
    EXPECT_TRUE(std::isinf(c.candidates[0].path_length));
    // The goal lies inside the pen.
    const Goal& goal = *c.candidates[0].goal;
    EXPECT_GT(goal.x, 3.0);
    EXPECT_LT(goal.x, 4.8);
    EXPECT_GT(goal.y, 0.9);
    EXPECT_LT(goal.y, 3.1);
}

TEST(Grounder, StartFarFromFreeSpaceReachesNothing) {
    MapBuilder m = BoxRoom();
    m.Box({2.0f, 1.5f, 0.0f}, {2.8f, 2.1f, 0.75f}, kTable);
    const core::Scene map = m.Build();
    Grounder gr(map, m.labels, {}, GroundOptions{}, Eigen::Vector2d(20.0, 20.0));
    EXPECT_EQ(gr.start().cell, -1);
    EXPECT_FALSE(gr.start().reason.empty());
    const ClassGrounding t = gr.Ground(kTable);
    ASSERT_EQ(t.candidates.size(), 1u);
    EXPECT_TRUE(t.candidates[0].goal);
    EXPECT_FALSE(t.candidates[0].reachable);
}

TEST(Grounder, FloorIsTheLowestLargeLevel) {
    MapBuilder m = BoxRoom(0.3f);
    m.Quad({0, 0, 2.8f}, {0, 4, 0}, {5, 0, 0}, 22);          // a ceiling as large as the floor
    m.Box({2.0f, 1.5f, 0.3f}, {2.8f, 2.1f, 1.05f}, kTable);  // a table top: a small level
    m.Quad({0.5f, 3.0f, 0.05f}, {0.3f, 0, 0}, {0, 0.3f, 0}, kTable);  // a small level below it
    const core::Scene map = m.Build();
    const FloorEstimate f = EstimateFloor(map, GroundOptions{});
    EXPECT_TRUE(f.found);
    EXPECT_NEAR(f.z, 0.3, 1e-6);
}

TEST(Grounder, OpeningKeepsWallStripsAndDropsSpecks) {
    MapBuilder m = BoxRoom();
    m.Box({1.0f, 3.985f, 1.2f}, {1.9f, 4.0f, 1.7f}, kPicture);  // 1.5 cm thick on the north wall
    m.Box({3.0f, 2.0f, 0.0f}, {3.02f, 2.02f, 0.02f}, kChair);   // a 2 cm speck
    const core::Scene map = m.Build();
    GroundOptions o;
    o.min_component_area = 0;
    Grounder gr(map, m.labels, {}, o, std::nullopt);
    const ClassGrounding p = gr.Ground(kPicture);
    ASSERT_EQ(p.mask.kept.size(), 1u);
    EXPECT_NEAR(p.mask.kept[0].box_max.x() - p.mask.kept[0].box_min.x(), 0.9, 2 * o.cell);
    EXPECT_TRUE(gr.Ground(kChair).mask.kept.empty());
    // Without the opening the speck is a component.
    o.open_cells = 0;
    Grounder raw(map, m.labels, {}, o, std::nullopt);
    EXPECT_EQ(raw.Ground(kChair).mask.kept.size(), 1u);
}

TEST(Grounder, MinConfidenceAndAreaDropComponents) {
    MapBuilder m = BoxRoom();
    m.Box({2.0f, 1.5f, 0.0f}, {2.8f, 2.1f, 0.75f}, kTable);
    const core::Scene map = m.Build();
    std::vector<float> conf(m.labels.size(), 0.9f);
    GroundOptions o;
    o.min_confidence = 0.95;
    Grounder low(map, m.labels, conf, o, std::nullopt);
    EXPECT_TRUE(low.Ground(kTable).candidates.empty());
    o.min_confidence = 0.5;
    Grounder ok(map, m.labels, conf, o, std::nullopt);
    const ClassGrounding t = ok.Ground(kTable);
    ASSERT_EQ(t.candidates.size(), 1u);
    EXPECT_NEAR(t.mask.kept[0].mean_confidence, 0.9, 1e-6);
    o.min_component_area = 1.0;
    Grounder big(map, m.labels, conf, o, std::nullopt);
    const ClassGrounding b = big.Ground(kTable);
    EXPECT_TRUE(b.candidates.empty());
    EXPECT_EQ(b.mask.dropped_small, 1);
}

TEST(Query, BestCosineAndThreshold) {
    core::MatrixXfR protos(3, 2);
    protos << 1, 0, 0, 1, 0.6f, 0.8f;
    const std::vector<std::string> names = {"a", "b", "c"};
    const QueryMatch m = MatchQuery(Eigen::RowVector2f(0.5f, 1.0f), protos, names, 0.5);
    EXPECT_TRUE(m.matched);
    EXPECT_EQ(m.class_index, 2);
    EXPECT_NEAR(m.cosine, (0.3 + 0.8) / std::sqrt(1.25), 1e-6);
    const QueryMatch n = MatchQuery(Eigen::RowVector2f(-1.0f, -1.0f), protos, names, 0.5);
    EXPECT_FALSE(n.matched);
    EXPECT_NE(n.reason.find("below --min-similarity"), std::string::npos);
    EXPECT_FALSE(MatchQuery(Eigen::RowVector2f(0, 0), protos, names, 0.5).matched);
}

TEST(GroundOptions, ValidateAndStandoff) {
    GroundOptions o;
    EXPECT_NO_THROW(o.Validate());
    o.cell = 0;
    EXPECT_THROW(o.Validate(), core::ConfigError);
    o = GroundOptions{};
    o.robot_height = 0.05;
    EXPECT_THROW(o.Validate(), core::ConfigError);
    o = GroundOptions{};
    o.ParseStandoff("0.2:0.8");
    EXPECT_DOUBLE_EQ(o.standoff_min, 0.2);
    EXPECT_DOUBLE_EQ(o.standoff_max, 0.8);
    for (const char* bad : {"", "0.5", "1:0.5", "a:b", "0.3:", "-1:2", "0.3:1.0:2"})
        EXPECT_THROW(o.ParseStandoff(bad), core::ConfigError) << bad;
}

}  // namespace
}  // namespace utto::ground

// Object context of a voxel grid on an analytic room: a 4 m x 4 m floor, a 2.5 m wall along x = 0
// and a table (a 1.2 m x 0.8 m top at 0.75 m on four legs) whose statistics are known exactly.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <vector>

#include "utto/core/error.hpp"
#include "utto/core/knn.hpp"
#include "utto/models/context_features.hpp"
#include "utto/models/geometric_descriptors.hpp"

namespace utto::models {
namespace {

struct Room {
    VoxelGrid grid;
    std::vector<int> part;  // per voxel: 0 floor, 1 wall, 2 table top, 3 leg
};

constexpr float kTopZ = 0.75f;

Room MakeRoom() {
    std::vector<Eigen::Vector3f> p, n;
    std::vector<int> part;
    auto add = [&](float x, float y, float z, const Eigen::Vector3f& nrm, int k) {
        p.emplace_back(x, y, z);
        n.push_back(nrm);
        part.push_back(k);
    };
    const float h = 0.01f;
    for (int i = 0; i < 400; ++i)
        for (int j = 0; j < 400; ++j) {
            const float x = 0.005f + i * h, y = 0.005f + j * h;
            const bool under_leg = std::abs(std::abs(x - 2.0f) - 0.55f) < 0.03f &&
                                   std::abs(std::abs(y - 2.0f) - 0.35f) < 0.03f;
            if (!under_leg) add(x, y, 0.0f, Eigen::Vector3f::UnitZ(), 0);
        }
    for (int j = 0; j < 400; ++j)
        for (int k = 0; k < 250; ++k)
            add(-0.01f, 0.005f + j * h, 0.005f + k * h, Eigen::Vector3f::UnitX(), 1);
    for (int i = 0; i < 120; ++i)
        for (int j = 0; j < 80; ++j)
            add(1.405f + i * h, 1.605f + j * h, kTopZ, Eigen::Vector3f::UnitZ(), 2);
    // Legs: 4 cm square posts from the floor to the top, sampled on their four faces.
    for (int sx = -1; sx <= 1; sx += 2)
        for (int sy = -1; sy <= 1; sy += 2) {
            const float cx = 2.0f + 0.55f * sx, cy = 2.0f + 0.35f * sy;
            for (int k = 0; k < 74; ++k) {
                const float z = 0.005f + k * h;
                for (int t = 0; t < 4; ++t) {
                    const float u = -0.02f + t * h;
                    add(cx - 0.02f, cy + u, z, -Eigen::Vector3f::UnitX(), 3);
                    add(cx + 0.02f, cy + u, z, Eigen::Vector3f::UnitX(), 3);
                    add(cx + u, cy - 0.02f, z, -Eigen::Vector3f::UnitY(), 3);
                    add(cx + u, cy + 0.02f, z, Eigen::Vector3f::UnitY(), 3);
                }
            }
        }
    core::Points3f P(Eigen::Index(p.size()), 3), N(Eigen::Index(p.size()), 3);
    for (size_t i = 0; i < p.size(); ++i) {
        P.row(Eigen::Index(i)) = p[i].transpose();
        N.row(Eigen::Index(i)) = n[i].transpose();
    }
    Room r;
    r.grid = Voxelize(P, N, 0.02f);
    r.part.assign(size_t(r.grid.NumVoxels()), -1);
    for (size_t i = 0; i < p.size(); ++i) r.part[size_t(r.grid.point_voxel[i])] = part[i];
    return r;
}

// The one id most voxels of `part` carry, and the share that carry it.
std::pair<int32_t, double> Majority(const std::vector<int32_t>& id, const std::vector<int>& part,
                                    int which) {
    std::map<int32_t, int> count;
    int total = 0;
    for (size_t v = 0; v < id.size(); ++v) {
        if (part[v] != which) continue;
        ++count[id[v]];
        ++total;
    }
    std::pair<int32_t, int> best{-1, 0};
    for (const auto& [k, c] : count)
        if (c > best.second) best = {k, c};
    return {best.first, double(best.second) / double(total)};
}

TEST(ContextFeatures, PatchesFollowThePlanesAndNeverCrossAFold) {
    const Room room = MakeRoom();
    const std::vector<int32_t> patch = SegmentPatches(room.grid, room.grid.normals, {});
    const auto floor = Majority(patch, room.part, 0);
    const auto wall = Majority(patch, room.part, 1);
    const auto top = Majority(patch, room.part, 2);
    EXPECT_GT(floor.second, 0.99);
    EXPECT_GT(wall.second, 0.99);
    EXPECT_GT(top.second, 0.99);
    EXPECT_NE(floor.first, wall.first);
    EXPECT_NE(floor.first, top.first);
    EXPECT_NE(wall.first, top.first);
    // The same input gives the same patches.
    EXPECT_EQ(patch, SegmentPatches(room.grid, room.grid.normals, {}));
}

TEST(ContextFeatures, StructureObjectsAndWallDistanceMatchTheRoom) {
    const Room room = MakeRoom();
    const core::MatrixXfR f =
        ComputeContextFeatures(room.grid, room.grid.normals, 0.0f, 2.5f, ContextOptions{});
    ASSERT_EQ(f.cols(), kContextFeatures);
    int checked_top = 0;
    for (int64_t v = 0; v < room.grid.NumVoxels(); ++v) {
        const auto row = f.row(v);
        const float x = room.grid.centroids(v, 0);
        switch (room.part[size_t(v)]) {
            case 0:  // floor: structure, flat, spans the room
                EXPECT_EQ(row(8), 1.0f) << v;
                EXPECT_EQ(row(7), 0.0f) << v;
                EXPECT_NEAR(row(4), 4.0f, 0.1f) << v;
                break;
            case 1:  // wall: structure, vertical, 2.5 m high, 4 m wide
                EXPECT_EQ(row(7), 1.0f) << v;
                EXPECT_LT(row(1), 0.05f) << v;
                EXPECT_NEAR(row(3) - row(2), 2.5f, 0.05f) << v;
                EXPECT_NEAR(row(16), 0.0f, 1e-6f) << v;
                break;
            case 2: {  // table top: a 1.2 x 0.8 patch at 0.75 m, in an object from the floor up
                ++checked_top;
                EXPECT_EQ(row(7) + row(8), 0.0f) << v;
                EXPECT_NEAR(row(0), std::log(1.2f * 0.8f), 0.05f) << v;
                EXPECT_NEAR(row(2), kTopZ, 0.011f) << v;
                EXPECT_NEAR(row(3), kTopZ, 0.011f) << v;
                EXPECT_NEAR(row(4), 1.2f, 0.03f) << v;
                EXPECT_NEAR(row(5), 0.8f, 0.03f) << v;
                EXPECT_NEAR(row(10), 0.0f, 0.02f) << v;  // the object reaches down the legs
                EXPECT_NEAR(row(11), kTopZ, 0.011f) << v;
                EXPECT_NEAR(row(15), 1.0f, 0.03f) << v;  // at the object's top
                // Horizontal distance to the wall plane x = -0.01.
                EXPECT_NEAR(row(16), x + 0.01f, 0.011f) << v;
                break;
            }
            default:
                break;
        }
    }
    EXPECT_EQ(checked_top, 60 * 40);
    EXPECT_EQ(f, ComputeContextFeatures(room.grid, room.grid.normals, 0.0f, 2.5f, {}));
}

// A wall of which furniture hides all but 1 m, and a 1.8 m tall, 1.2 m wide cabinet front 0.6 m
// in front of it: the wall has nothing behind it and is structure, the front is not.
TEST(ContextFeatures, AWallHasNothingBehindIt) {
    std::vector<Eigen::Vector3f> p, n;
    std::vector<int> part;
    for (int j = 0; j < 300; ++j) {
        for (int k = 0; k < 100; ++k) {  // wall x = 0, seen from z = 1.0 to 2.0
            p.emplace_back(0.0f, 0.005f + j * 0.01f, 1.0f + k * 0.01f);
            n.push_back(Eigen::Vector3f::UnitX());
            part.push_back(1);
        }
    }
    for (int j = 0; j < 120; ++j) {
        for (int k = 0; k < 180; ++k) {  // the front, x = 0.6, y 0.9-2.1, z 0-1.8
            p.emplace_back(0.6f, 0.905f + j * 0.01f, 0.005f + k * 0.01f);
            n.push_back(Eigen::Vector3f::UnitX());
            part.push_back(4);
        }
    }
    for (int i = 0; i < 300; ++i) {
        for (int j = 0; j < 300; ++j) {  // floor
            p.emplace_back(0.005f + i * 0.01f, 0.005f + j * 0.01f, 0.0f);
            n.push_back(Eigen::Vector3f::UnitZ());
            part.push_back(0);
        }
    }
    core::Points3f P(Eigen::Index(p.size()), 3), N(Eigen::Index(p.size()), 3);
    for (size_t i = 0; i < p.size(); ++i) {
        P.row(Eigen::Index(i)) = p[i].transpose();
        N.row(Eigen::Index(i)) = n[i].transpose();
    }
    const VoxelGrid g = Voxelize(P, N, 0.02f);
    std::vector<int> vpart(size_t(g.NumVoxels()), -1);
    for (size_t i = 0; i < p.size(); ++i) vpart[size_t(g.point_voxel[i])] = part[i];
    const core::MatrixXfR f = ComputeContextFeatures(g, g.normals, 0.0f, 2.0f, {});
    int walls = 0, fronts = 0;
    for (int64_t v = 0; v < g.NumVoxels(); ++v) {
        if (vpart[size_t(v)] == 1) {
            EXPECT_EQ(f(v, 7), 1.0f) << v;
            ++walls;
        } else if (vpart[size_t(v)] == 4) {
            EXPECT_EQ(f(v, 7), 0.0f) << v;
            EXPECT_NEAR(f(v, 16), 0.6f, 0.011f) << v;  // 0.6 m from the wall
            ++fronts;
        }
    }
    EXPECT_GT(walls, 1000);
    EXPECT_GT(fronts, 1000);
}

// The distance-to-wall column is the exact distance to the nearest wall voxel (capped): two walls
// meeting in a corner and a floor reaching past them, checked against a brute-force search and
// the kd-tree, float for float.
TEST(ContextFeatures, WallDistanceIsTheNearestWallVoxelExactly) {
    std::vector<Eigen::Vector3f> p, n;
    for (int j = 0; j < 100; ++j) {
        for (int k = 0; k < 63; ++k) {  // walls x = 0 and y = 0, 4 m long, 2.5 m high
            p.emplace_back(0.0f, 0.013f + j * 0.04f, 0.01f + k * 0.04f);
            n.push_back(Eigen::Vector3f::UnitX());
            p.emplace_back(0.017f + j * 0.04f, 0.0f, 0.01f + k * 0.04f);
            n.push_back(Eigen::Vector3f::UnitY());
        }
    }
    for (int i = 0; i < 150; ++i) {
        for (int j = 0; j < 150; ++j) {  // floor 6 m x 6 m: its far corner is beyond the cap
            p.emplace_back(0.011f + i * 0.04f, 0.019f + j * 0.04f, 0.0f);
            n.push_back(Eigen::Vector3f::UnitZ());
        }
    }
    core::Points3f P(Eigen::Index(p.size()), 3), N(Eigen::Index(p.size()), 3);
    for (size_t i = 0; i < p.size(); ++i) {
        P.row(Eigen::Index(i)) = p[i].transpose();
        N.row(Eigen::Index(i)) = n[i].transpose();
    }
    const VoxelGrid g = Voxelize(P, N, 0.02f);
    const ContextOptions o;
    const core::MatrixXfR f = ComputeContextFeatures(g, g.normals, 0.0f, 2.5f, o);
    std::vector<float> wall_xy;
    for (int64_t v = 0; v < g.NumVoxels(); ++v) {
        if (f(v, 7) != 1.0f) continue;
        wall_xy.push_back(g.centroids(v, 0));
        wall_xy.push_back(g.centroids(v, 1));
    }
    const auto num_wall = static_cast<int64_t>(wall_xy.size() / 2);
    ASSERT_GT(num_wall, 10000);  // both walls
    const core::KdTree tree(wall_xy.data(), num_wall, 2);
    int capped = 0;
    for (int64_t v = 0; v < g.NumVoxels(); v += 3) {  // a third of them: the brute force is slow
        const float x = g.centroids(v, 0), y = g.centroids(v, 1);
        float best = std::numeric_limits<float>::infinity();
        for (int64_t w = 0; w < num_wall; ++w) {
            float sq = 0.0f;
            const float dx = x - wall_xy[size_t(2 * w)];
            sq += dx * dx;
            const float dy = y - wall_xy[size_t(2 * w + 1)];
            sq += dy * dy;
            best = std::min(best, sq);
        }
        const float expected = std::min(o.max_wall_distance, std::sqrt(best));
        ASSERT_EQ(f(v, kContextFeatures - 1), expected) << v << " at " << x << ", " << y;
        int32_t idx = -1;
        float tree_sq = 0.0f;
        const float q[2] = {x, y};
        ASSERT_EQ(tree.Knn(q, 1, &idx, &tree_sq), 1);
        ASSERT_EQ(f(v, kContextFeatures - 1), std::min(o.max_wall_distance, std::sqrt(tree_sq)));
        capped += expected == o.max_wall_distance ? 1 : 0;
    }
    EXPECT_GT(capped, 300);  // the far corner of the floor
}

// The same room sampled 5x more sparsely (vertices 10 cm apart, as a coarse mesh has them) keeps
// its structure: the graph's links and the area per voxel follow the spacing.
TEST(ContextFeatures, SparseSamplesDescribeTheSameRoom) {
    const Room dense = MakeRoom();
    core::Points3f P, N;
    std::vector<int> part;
    {
        std::vector<int64_t> keep;
        for (int64_t v = 0; v < dense.grid.NumVoxels(); ++v) {
            const auto c = (dense.grid.centroids.row(v) / 0.1f).array();
            // One voxel per 10 cm cell: the one nearest the cell's corner.
            if ((c - c.floor()).maxCoeff() < 0.2f) keep.push_back(v);
        }
        P.resize(Eigen::Index(keep.size()), 3);
        N.resize(Eigen::Index(keep.size()), 3);
        for (size_t i = 0; i < keep.size(); ++i) {
            P.row(Eigen::Index(i)) = dense.grid.centroids.row(keep[i]);
            N.row(Eigen::Index(i)) = dense.grid.normals.row(keep[i]);
            part.push_back(dense.part[size_t(keep[i])]);
        }
    }
    const VoxelGrid g = Voxelize(P, N, 0.02f);
    ASSERT_EQ(g.NumVoxels(), P.rows());
    const core::MatrixXfR f = ComputeContextFeatures(g, g.normals, 0.0f, 2.5f, {});
    for (int64_t v = 0; v < g.NumVoxels(); ++v) {
        if (part[size_t(v)] == 0) {
            EXPECT_EQ(f(v, 8), 1.0f) << v;
            EXPECT_NEAR(f(v, 0), std::log(16.0f), 0.25f) << v;  // 4 m x 4 m
        }
        if (part[size_t(v)] == 1) {
            EXPECT_EQ(f(v, 7), 1.0f) << v;
        }
    }
}

TEST(ContextFeatures, DescriptorsAppendTheContextWhenAsked) {
    const Room room = MakeRoom();
    DescriptorOptions plain;
    DescriptorOptions with = plain;
    with.context = true;
    EXPECT_EQ(DescriptorDim(with), DescriptorDim(plain) + kContextFeatures);
    const core::MatrixXfR a = ComputeDescriptors(room.grid, plain);
    const core::MatrixXfR b = ComputeDescriptors(room.grid, with);
    EXPECT_EQ(b.leftCols(a.cols()), a);
    EXPECT_TRUE(b.allFinite());
}

TEST(ContextFeatures, BadOptionsNameTheField) {
    const Room room = MakeRoom();
    ContextOptions o;
    o.threshold = 0.0f;
    try {
        (void)ComputeContextFeatures(room.grid, room.grid.normals, 0.0f, 2.5f, o);
        FAIL() << "expected ConfigError";
    } catch (const core::ConfigError& e) {
        EXPECT_NE(std::string(e.what()).find("threshold"), std::string::npos);
    }
    o = {};
    o.link_voxels = 1.0f;
    EXPECT_THROW((void)SegmentPatches(room.grid, room.grid.normals, o), core::ConfigError);
    EXPECT_THROW((void)SegmentPatches(room.grid, core::Points3f(3, 3), {}), core::Error);
}

}  // namespace
}  // namespace utto::models

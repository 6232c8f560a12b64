// phi_v on a SynthRooms room with the built-in image encoder: coverage with R = 12, determinism
// across thread counts, and a weak semantic sanity check (same wall closer than wall vs chair).
#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <cstdio>
#include <cstring>
#include <map>
#include <random>

#include "utto/models/builtin_image_encoder.hpp"
#include "utto/pipelines/phi.hpp"
#include "utto/synth/labels.hpp"
#include "utto/synth/room.hpp"

namespace {

using namespace utto;

/// The first validation-range room (seed >= 0) of generator 1 with chairs in it.
const synth::Room& RoomWithChairs() {
    static const synth::Room room = [] {
        for (uint64_t seed = 0;; ++seed) {
            synth::RoomOptions o;
            o.seed = seed;
            o.generator = 1;  // furniture only: generator 2's clutter hides more (77.9% seen)
            synth::Room r = synth::GenerateRoom(o);
            for (double l : r.mesh.scalars.at("label"))
                if (static_cast<int>(l) == synth::nyu40::kChair) return r;
        }
    }();
    return room;
}

const pipelines::PhiResult& RoomPhi() {
    static const pipelines::PhiResult r = [] {
        const models::BuiltinImageEncoder enc;
        return pipelines::ComputeVertexFeatures(RoomWithChairs().mesh, enc,
                                                pipelines::PhiOptions{});
    }();
    return r;
}

TEST(PhiRoom, MostVerticesAreSeenWithTwelveViews) {
    const auto& r = RoomPhi();
    const int64_t n = RoomWithChairs().mesh.NumVertices();
    int64_t nonzero = 0;
    for (int64_t i = 0; i < n; ++i) nonzero += r.phi.row(i).norm() > 0.0f;
    const double fraction = static_cast<double>(nonzero) / static_cast<double>(n);
    std::printf("room seed %llu: %lld vertices, phi non-zero for %.1f%% (R = 12)\n",
                static_cast<unsigned long long>(RoomWithChairs().seed), static_cast<long long>(n),
                100.0 * fraction);
    EXPECT_EQ(nonzero, r.seen_vertices);
    std::map<int, std::pair<int64_t, int64_t>> per_label;  // label -> (seen, all)
    const auto& label = RoomWithChairs().mesh.scalars.at("label");
    for (int64_t i = 0; i < n; ++i) {
        auto& [seen, all] = per_label[static_cast<int>(label[i])];
        seen += r.phi.row(i).norm() > 0.0f;
        ++all;
    }
    for (const auto& [l, c] : per_label)
        std::printf("  label %d: %lld of %lld seen\n", l, static_cast<long long>(c.first),
                    static_cast<long long>(c.second));
    EXPECT_GT(fraction, 0.8);
}

TEST(PhiRoom, DeterministicAcrossThreadCounts) {
    const models::BuiltinImageEncoder enc;
    pipelines::PhiOptions o;
    o.views = 4;
    pipelines::PhiResult one, two;
    tbb::task_arena(1).execute(
        [&] { one = pipelines::ComputeVertexFeatures(RoomWithChairs().mesh, enc, o); });
    tbb::task_arena(2).execute(
        [&] { two = pipelines::ComputeVertexFeatures(RoomWithChairs().mesh, enc, o); });
    ASSERT_EQ(one.phi.rows(), two.phi.rows());
    EXPECT_EQ(std::memcmp(one.phi.data(), two.phi.data(), sizeof(float) * one.phi.size()), 0);
}

TEST(PhiRoom, SameWallIsCloserThanWallAndChair) {
    const core::Scene& mesh = RoomWithChairs().mesh;
    const auto& phi = RoomPhi().phi;
    const auto& label = mesh.scalars.at("label");
    const auto& instance = mesh.scalars.at("instance");
    std::vector<int64_t> walls, chairs;
    for (int64_t i = 0; i < mesh.NumVertices(); ++i) {
        if (phi.row(i).norm() == 0.0f) continue;
        if (static_cast<int>(label[i]) == synth::nyu40::kWall) walls.push_back(i);
        if (static_cast<int>(label[i]) == synth::nyu40::kChair) chairs.push_back(i);
    }
    ASSERT_GT(walls.size(), 100u);
    ASSERT_GT(chairs.size(), 20u);
    std::mt19937_64 rng(5);
    double same = 0.0, cross = 0.0;
    const int pairs = 4000;
    for (int k = 0; k < pairs; ++k) {
        const int64_t a = walls[rng() % walls.size()];
        int64_t b = walls[rng() % walls.size()];
        while (instance[b] != instance[a]) b = walls[rng() % walls.size()];
        const int64_t c = chairs[rng() % chairs.size()];
        same += (phi.row(a) - phi.row(b)).norm();
        cross += (phi.row(a) - phi.row(c)).norm();
    }
    same /= pairs;
    cross /= pairs;
    std::printf(
        "mean phi distance: same wall %.4f, wall-chair %.4f (%zu wall, %zu chair vertices)\n", same,
        cross, walls.size(), chairs.size());
    EXPECT_LT(same, cross);
}

}  // namespace

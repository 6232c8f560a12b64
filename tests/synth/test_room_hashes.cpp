// Pins a few SynthRooms rooms and walks by a hash of their content, so that any change to the
// generator (a draw moved, a constant changed, a compiler that orders draws otherwise) shows here.
// Coordinates are hashed at 0.1 mm (angles at 1e-5), so that builds which contract floating-point
// operations differently (FMA or not) hash alike; everything discrete is hashed exactly.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>

#include "utto/synth/room.hpp"
#include "utto/synth/trajectory.hpp"

namespace {

using namespace utto::synth;

/// FNV-1a over 64-bit words.
class Hasher {
  public:
    void Add(int64_t v) {
        auto u = static_cast<uint64_t>(v);
        for (int b = 0; b < 8; ++b) {
            state_ ^= (u >> (8 * b)) & 0xFFU;
            state_ *= 0x100000001B3ULL;
        }
    }
    void Add(double v, double quantum) { Add(static_cast<int64_t>(std::llround(v / quantum))); }
    void Add(const std::string& s) {
        Add(static_cast<int64_t>(s.size()));
        for (const char c : s) Add(static_cast<int64_t>(c));
    }
    [[nodiscard]] uint64_t Value() const { return state_; }

  private:
    uint64_t state_ = 0xCBF29CE484222325ULL;
};

constexpr double kMetre = 1e-4;
constexpr double kAngle = 1e-5;

uint64_t HashRoom(const Room& room) {
    Hasher h;
    h.Add(static_cast<int64_t>(room.type));
    h.Add(static_cast<int64_t>(room.l_shaped));
    h.Add(static_cast<int64_t>(room.has_ceiling));
    h.Add(static_cast<int64_t>(room.attempts));
    h.Add(room.height, kMetre);
    for (const auto& p : room.outline) {
        h.Add(p.x(), kMetre);
        h.Add(p.y(), kMetre);
    }
    const auto& mesh = room.mesh;
    h.Add(mesh.NumVertices());
    h.Add(static_cast<int64_t>(mesh.faces.rows()));
    for (int64_t i = 0; i < mesh.NumVertices(); ++i)
        for (int c = 0; c < 3; ++c) h.Add(mesh.positions(i, c), kMetre);
    for (int64_t f = 0; f < mesh.faces.rows(); ++f)
        for (int c = 0; c < 3; ++c) h.Add(static_cast<int64_t>(mesh.faces(f, c)));
    for (const auto& [name, values] : mesh.scalars) {
        h.Add(name);
        for (const double v : values) h.Add(static_cast<int64_t>(v));
    }
    for (const auto& o : room.objects) {
        h.Add(static_cast<int64_t>(o.instance));
        h.Add(static_cast<int64_t>(o.label));
        h.Add(o.category);
        for (int c = 0; c < 3; ++c) {
            h.Add(o.center[c], kMetre);
            h.Add(o.size[c], kMetre);
        }
        h.Add(o.yaw, kAngle);
    }
    return h.Value();
}

uint64_t HashWalk(const Trajectory& walk) {
    Hasher h;
    h.Add(static_cast<int64_t>(walk.poses.size()));
    h.Add(static_cast<int64_t>(walk.frame_skip));
    for (const auto& pose : walk.poses) {
        for (int c = 0; c < 3; ++c) h.Add(pose.translation()[c], kMetre);
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c) h.Add(pose.linear()(r, c), kAngle);
    }
    return h.Value();
}

struct Pinned {
    int generator;
    uint64_t seed;
    uint64_t room;
    uint64_t walk;
};

// Hashes of the rooms (default RoomOptions but the generator) and of their first 30-frame walks
// (default TrajectoryOptions otherwise, walk seed = room seed). A change here changes every figure
// computed on SynthRooms: update the values only with a deliberate generator change, and say so.
// Generator 1's values are those from before generator 2 existed: its rooms stay reproducible.
// Seed 7's walk holds a near-tie in the view planner that fusing multiply-adds into FMAs (GCC's
// default contraction) tips the other way; the project compiles with -ffp-contract=off
// (cmake/UttoTargets.cmake), which gives this walk on every build, with FMA hardware or without.
constexpr Pinned kPinned[] = {
    {1, 0, 0x5560fa03f3710ad0ULL, 0x8373749b2f9fb247ULL},
    {1, 7, 0xc4e215a5f960163ULL, 0xfb9ff7b78e8d9da6ULL},
    {1, 42, 0x8da5bf89cc70c6dULL, 0xb16ebd6d7cad6738ULL},
    {1, 1234, 0x889af1bd041afc84ULL, 0xf7a5463b70dcf402ULL},
    {2, 0, 0x37b4c57c831f9a28ULL, 0x32565bdc8f8acb63ULL},
    {2, 7, 0x3ce0a4d507f35373ULL, 0xfb9ff7b78e8d9da6ULL},
    {2, 42, 0x855ed5637b6e29b1ULL, 0x10df9dd53f741f01ULL},
    {2, 1234, 0x9d2d826f0e414267ULL, 0xf7a5463b70dcf402ULL},
};

TEST(RoomHashes, PinnedRoomsAndWalksAreUnchanged) {
    for (const Pinned& p : kPinned) {
        RoomOptions options;
        options.seed = p.seed;
        options.generator = p.generator;
        const Room room = GenerateRoom(options);
        TrajectoryOptions walk_options;
        walk_options.frames = 30;
        const Trajectory walk = MakeTrajectory(room, walk_options, p.seed);
        EXPECT_EQ(HashRoom(room), p.room)
            << "generator " << p.generator << " room of seed " << p.seed << ": 0x" << std::hex
            << HashRoom(room) << "ULL";
        EXPECT_EQ(HashWalk(walk), p.walk)
            << "generator " << p.generator << " walk of seed " << p.seed << ": 0x" << std::hex
            << HashWalk(walk) << "ULL";
    }
}

TEST(RoomHashes, TheHashSeesOneVertexMoveAndOneLabelChange) {
    RoomOptions options;
    options.seed = 7;
    const Room room = GenerateRoom(options);
    const uint64_t base = HashRoom(room);
    Room moved = room;
    moved.mesh.positions(0, 0) += 2.0F * static_cast<float>(kMetre);
    EXPECT_NE(HashRoom(moved), base);
    Room relabelled = room;
    relabelled.mesh.scalars.at("label").back() += 1.0;
    EXPECT_NE(HashRoom(relabelled), base);
    EXPECT_EQ(HashRoom(GenerateRoom(options)), base);
}

}  // namespace

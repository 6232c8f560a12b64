// The in-memory API as the backbone trainer and the reconstruction tests use it: the umbrella
// header's example, and per-pixel labels that agree with the mesh labels of the hit surface.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "utto/synth/synth.hpp"

namespace {

using namespace utto::synth;

TEST(SynthApi, RoomToNoisyLabelledFramesInMemory) {
    RoomOptions ro;
    ro.seed = 100042;
    const Room room = GenerateRoom(ro);
    TrajectoryOptions to;
    to.frames = 5;
    const Trajectory traj = MakeTrajectory(room, to, ro.seed);
    const utto::render::DepthRenderer renderer(room.mesh);
    const utto::render::PinholeIntrinsics k = utto::render::PinholeIntrinsics{}.Resized(160, 120);
    std::set<int> mesh_labels;
    for (double l : room.mesh.face_scalars.at("label")) mesh_labels.insert(static_cast<int>(l));
    for (size_t f = 0; f < traj.poses.size(); ++f) {
        const utto::render::DepthFrame ideal = renderer.Render(traj.poses[f], k);
        const std::vector<float> depth = ApplySensorNoise(ideal, SensorNoise{}, ro.seed, f);
        ASSERT_EQ(depth.size(), ideal.depth.size());
        int hits = 0;
        std::vector<float> diff;
        for (size_t i = 0; i < depth.size(); ++i) {
            if (ideal.depth[i] > 0) {
                ++hits;
                ASSERT_TRUE(mesh_labels.count(ideal.label[i]));
                ASSERT_GT(ideal.instance[i], 0);
            } else {
                ASSERT_EQ(ideal.label[i], 0);
            }
            if (depth[i] > 0) {
                diff.push_back(std::abs(depth[i] - ideal.depth[i]));
            }
        }
        EXPECT_GT(hits, static_cast<int>(depth.size()) / 2);
        ASSERT_GT(diff.size(), depth.size() / 4);
        std::nth_element(diff.begin(), diff.begin() + static_cast<std::ptrdiff_t>(diff.size() / 2),
                         diff.end());
        EXPECT_LT(diff[diff.size() / 2], 0.02F);
    }
}

}  // namespace

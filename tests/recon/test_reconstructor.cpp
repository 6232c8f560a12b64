// recon::Reconstructor on exact renderings of the analytic room: the poses against the orbit's,
// the mesh against the analytic surface, the steps by hand against Run(), and the options'
// validation and run-record JSON.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "../common/synthetic_depth.hpp"
#include "utto/core/error.hpp"
#include "utto/recon/reconstructor.hpp"
#include "utto/recon/se3.hpp"

namespace utto::recon {
namespace {

constexpr int kFrames = 20;

class RenderedFrames final : public DepthFrames {
  public:
    RenderedFrames(const Intrinsics& k, int n) {
        for (int i = 0; i < n; ++i)
            frames_.push_back(testing::RenderDepth(room_, k, testing::OrbitPose(i, n)));
    }
    [[nodiscard]] int64_t size() const override { return static_cast<int64_t>(frames_.size()); }
    [[nodiscard]] DepthImage Load(int64_t index) const override {
        ++loads;
        return frames_[static_cast<size_t>(index)];
    }
    [[nodiscard]] const testing::AnalyticRoom& room() const { return room_; }
    mutable int loads = 0;

  private:
    testing::AnalyticRoom room_;
    std::vector<DepthImage> frames_;
};

Reconstructor::Options FirstCameraOptions() {
    Reconstructor::Options o;
    o.tracker.tsdf.voxel_size = 0.02;
    o.use_fragments = false;
    o.world_frame = WorldFrame::kFirstCamera;
    return o;
}

TEST(Reconstructor, OrbitPosesAndMeshMatchTheRoom) {
    const Intrinsics k = testing::KinectLike(160);
    const RenderedFrames frames(k, kFrames);
    Reconstructor r(FirstCameraOptions(), k);
    const Reconstructor::Summary& s = r.Run(frames);
    EXPECT_EQ(s.frames, kFrames);
    EXPECT_TRUE(s.dropped.empty());
    EXPECT_EQ(s.Fragments(), 1);
    EXPECT_FALSE(s.fragments_used);
    EXPECT_FALSE(s.gravity.has_value());
    EXPECT_TRUE(s.world_from_tracking.isApprox(Eigen::Isometry3d::Identity()));
    EXPECT_EQ(frames.loads, kFrames);  // no re-integration without fragments
    ASSERT_EQ(r.poses().size(), static_cast<size_t>(kFrames));
    const Eigen::Isometry3d first = testing::OrbitPose(0, kFrames);
    for (int i = 0; i < kFrames; ++i) {
        const Eigen::Isometry3d truth = first.inverse() * testing::OrbitPose(i, kFrames);
        const Eigen::Isometry3d err = truth.inverse() * r.poses()[static_cast<size_t>(i)];
        // Within 1.5 voxels and 0.75 degrees: the host build stays within one voxel; the portable
        // build (-DUTTO_HOST_ARCH=OFF, no FMA, other rounding) drifts to 2.06 cm and 0.53 degrees
        // at the last of the 20 frames.
        EXPECT_LT(err.translation().norm(), 0.03) << "frame " << i;
        EXPECT_LT(RotationAngle(err) * 180.0 / M_PI, 0.75) << "frame " << i;
    }
    ASSERT_GT(r.mesh().NumVertices(), 1000);
    EXPECT_EQ(s.mesh.vertices, r.mesh().NumVertices());
    double sum = 0;
    for (int64_t v = 0; v < r.mesh().NumVertices(); ++v) {
        const Eigen::Vector3d p = r.mesh().positions.row(v).transpose().cast<double>();
        sum += frames.room().Distance(first * p);
    }
    EXPECT_LT(sum / static_cast<double>(r.mesh().NumVertices()), 0.01);
}

TEST(Reconstructor, StepsByHandGiveWhatRunGives) {
    const Intrinsics k = testing::KinectLike(160);
    const RenderedFrames frames(k, 12);
    Reconstructor a(FirstCameraOptions(), k), b(FirstCameraOptions(), k);
    a.Run(frames);
    b.TrackFrames(frames);
    b.RegisterFragments();
    b.Reintegrate(frames);
    b.ExtractMesh();
    b.AlignToWorld();
    ASSERT_EQ(a.poses().size(), b.poses().size());
    for (size_t i = 0; i < a.poses().size(); ++i)
        EXPECT_TRUE(a.poses()[i].matrix() == b.poses()[i].matrix()) << i;
    ASSERT_EQ(a.mesh().NumVertices(), b.mesh().NumVertices());
    EXPECT_TRUE(a.mesh().positions == b.mesh().positions);
}

/// Records every Load: its index, and how many loads were in flight at once; frame `fail_at`
/// throws.
class WatchedFrames final : public DepthFrames {
  public:
    WatchedFrames(const RenderedFrames& frames, int64_t fail_at = -1)
        : frames_(frames), fail_at_(fail_at) {}
    [[nodiscard]] int64_t size() const override { return frames_.size(); }
    [[nodiscard]] DepthImage Load(int64_t index) const override {
        const int now = ++in_flight_;
        int seen = most_in_flight.load();
        while (now > seen && !most_in_flight.compare_exchange_weak(seen, now)) {
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(2));  // widen any overlap
        {
            std::lock_guard<std::mutex> lock(mutex_);
            order.push_back(index);
        }
        --in_flight_;
        if (index == fail_at_) throw core::Error("frame " + std::to_string(index) + " unreadable");
        return frames_.Load(index);
    }
    mutable std::atomic<int> most_in_flight{0};
    mutable std::vector<int64_t> order;

  private:
    const RenderedFrames& frames_;
    int64_t fail_at_;
    mutable std::atomic<int> in_flight_{0};
    mutable std::mutex mutex_;
};

TEST(Reconstructor, FramesAreReadOneAtATimeInOrderTrackingThenReintegrating) {
    const Intrinsics k = testing::KinectLike(160);
    const RenderedFrames rendered(k, kFrames);
    const WatchedFrames frames(rendered);
    Reconstructor::Options o = FirstCameraOptions();
    o.use_fragments = true;
    o.fragments.frames_per_fragment = 8;
    Reconstructor r(o, k);
    const Reconstructor::Summary& s = r.Run(frames);
    ASSERT_TRUE(s.fragments_used);
    // Every frame once while tracking, then every fused frame once more, each pass in order.
    std::vector<int64_t> expected;
    for (int64_t i = 0; i < kFrames; ++i) expected.push_back(i);
    for (int64_t i = 0; i < kFrames; ++i)
        if (s.frames_tracked[static_cast<size_t>(i)].integrated) expected.push_back(i);
    EXPECT_EQ(frames.order, expected);
    EXPECT_EQ(frames.most_in_flight.load(), 1);
}

TEST(Reconstructor, AFrameThatCannotBeReadStopsTheRunWithItsError) {
    const Intrinsics k = testing::KinectLike(160);
    const RenderedFrames rendered(k, kFrames);
    const WatchedFrames frames(rendered, /*fail_at=*/5);
    Reconstructor r(FirstCameraOptions(), k);
    try {
        r.Run(frames);
        FAIL() << "Run returned";
    } catch (const core::Error& e) {
        EXPECT_STREQ(e.what(), "frame 5 unreadable");
    }
    // Read one ahead: frame 5 was read while frame 4 was tracked, and nothing after it.
    EXPECT_EQ(frames.order.back(), 5);
    EXPECT_EQ(r.summary().frames_tracked.size(), 5u);
}

TEST(Reconstructor, GravityFrameStandsTheRoomOnItsFloor) {
    const Intrinsics k = testing::KinectLike(160);
    const RenderedFrames frames(k, kFrames);
    Reconstructor::Options o = FirstCameraOptions();
    o.world_frame = WorldFrame::kGravity;
    Reconstructor r(o, k);
    const Reconstructor::Summary& s = r.Run(frames);
    ASSERT_TRUE(s.gravity.has_value());
    EXPECT_TRUE(s.gravity->floor_found);
    // The room's floor is z = 0 and its walls run along X and Y, as the gravity frame's.
    EXPECT_NEAR(r.poses()[0].translation().z(), testing::OrbitPose(0, kFrames).translation().z(),
                0.02);
    EXPECT_TRUE(s.world_from_tracking.isApprox(s.gravity->world_from_input));
    const nlohmann::json j = s.ToJson();
    EXPECT_EQ(j["world_frame"]["mode"], "gravity");
    EXPECT_TRUE(j["world_frame"]["floor_found"].get<bool>());
    EXPECT_EQ(j["tracking"]["frames"].size(), static_cast<size_t>(kFrames));
}

TEST(Reconstructor, OptionsNameTheBadField) {
    const auto message = [](const Reconstructor::Options& o) {
        try {
            o.Validate();
        } catch (const core::ConfigError& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    Reconstructor::Options o;
    o.tracker.icp.huber_delta = -1;
    EXPECT_NE(message(o).find("icp.huber_delta"), std::string::npos) << message(o);
    o = {};
    o.fragments.frames_per_fragment = 1;
    EXPECT_NE(message(o).find("fragments.frames_per_fragment"), std::string::npos) << message(o);
    o = {};
    o.mesh.min_component_triangles = -1;
    EXPECT_NE(message(o).find("mesh.min_component_triangles"), std::string::npos) << message(o);
    o = {};
    o.gravity.floor_share = 2;
    EXPECT_NE(message(o).find("gravity_frame.floor_share"), std::string::npos) << message(o);
    EXPECT_EQ(message(Reconstructor::Options{}), "no error");
    EXPECT_THROW(Reconstructor(o, testing::KinectLike(160)), core::ConfigError);
}

TEST(Reconstructor, OptionsToJsonHoldsEveryConfig) {
    Reconstructor::Options o;
    o.tracker.icp.degeneracy_ratio = 0.0125;
    o.tracker.tsdf.voxel_size = 0.02;
    o.fragments.icp_distances = {0.1, 0.05};
    o.mesh.taubin_iterations = 3;
    o.gravity.level_bin_m = 0.04;
    o.world_frame = WorldFrame::kFirstCamera;
    const nlohmann::json j = o.ToJson();
    EXPECT_EQ(j["tracker"]["icp"]["degeneracy_ratio"].get<double>(), 0.0125);
    EXPECT_EQ(j["tracker"]["tsdf"]["voxel_size"].get<double>(), 0.02);
    EXPECT_EQ(j["tracker"]["tsdf"]["truncation"].get<double>(), 0.08);  // 4 voxels when 0
    EXPECT_EQ(j["fragments"]["icp_distances"], nlohmann::json({0.1, 0.05}));
    EXPECT_EQ(j["mesh"]["taubin_iterations"].get<int>(), 3);
    EXPECT_EQ(j["gravity"]["level_bin_m"].get<double>(), 0.04);
    EXPECT_EQ(j["world_frame"], "first-camera");
    EXPECT_EQ(j["use_fragments"], true);
}

TEST(Reconstructor, WorldFrameNamesRoundTrip) {
    for (const WorldFrame f : {WorldFrame::kGravity, WorldFrame::kFirstCamera})
        EXPECT_EQ(ParseWorldFrame(WorldFrameName(f)), f);
    EXPECT_THROW(ParseWorldFrame("z-up"), core::ConfigError);
}

}  // namespace
}  // namespace utto::recon

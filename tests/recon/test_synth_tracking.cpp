// Depth-only tracking of SynthRooms scans (ATE of metres where tracking slides):
// the first 60 frames of 300-frame scans at 320x240 with sensor noise, against the scene's poses.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "utto/core/error.hpp"
#include "utto/recon/dense_tracker.hpp"
#include "utto/recon/trajectory_metrics.hpp"
#include "utto/synth/synth.hpp"

namespace {

using namespace utto;

/// Noise-free renderings of generator 1's seed-0 kitchen at 320x240, from poses near the start
/// of its scan (the stop / re-acquisition cases below).
struct KitchenCamera {
    synth::Room room = [] {
        synth::RoomOptions ro;
        ro.seed = 0;
        ro.generator = 1;
        return synth::GenerateRoom(ro);
    }();
    render::PinholeIntrinsics kc = render::PinholeIntrinsics{}.Resized(320, 240);
    render::DepthRenderer renderer{room.mesh};
    recon::Intrinsics k{kc.fx, kc.fy, kc.cx, kc.cy, kc.width, kc.height};
    Eigen::Isometry3d start = synth::MakeTrajectory(room, {}, 0).poses.front();

    [[nodiscard]] recon::DepthImage Frame(const Eigen::Isometry3d& pose) const {
        recon::DepthImage d;
        d.width = kc.width;
        d.height = kc.height;
        d.depth = renderer.Render(pose, kc).depth;
        return d;
    }
};

recon::TrajectoryErrors TrackScan(uint64_t seed, int frames, int* lost) {
    synth::RoomOptions ro;
    ro.seed = seed;
    ro.generator = 1;  // the rooms whose scans these cases were found on
    const synth::Room room = synth::GenerateRoom(ro);
    const synth::Trajectory traj = synth::MakeTrajectory(room, {}, seed);  // 300 frames, one round
    const render::PinholeIntrinsics kc = render::PinholeIntrinsics{}.Resized(320, 240);
    const render::DepthRenderer renderer(room.mesh);
    const recon::Intrinsics k{kc.fx, kc.fy, kc.cx, kc.cy, kc.width, kc.height};
    recon::DenseTracker tracker(recon::TrackerConfig{}, k);
    std::vector<Eigen::Isometry3d> est, ref;
    *lost = 0;
    for (int f = 0; f < frames; ++f) {
        const auto& pose = traj.poses[static_cast<size_t>(f)];
        recon::DepthImage d;
        d.width = kc.width;
        d.height = kc.height;
        d.depth = synth::ApplySensorNoise(renderer.Render(pose, kc), synth::SensorNoise{}, seed,
                                          static_cast<uint64_t>(f));
        const recon::FrameResult r = tracker.Process(d);
        *lost += r.tracked ? 0 : 1;
        est.push_back(r.pose);
        ref.push_back(pose);
    }
    return recon::EvaluateTrajectory(est, ref, std::vector<bool>(est.size(), true));
}

// Seed 1: a bathroom whose unplanned scan slid ~4 cm per frame along a weakly constrained
// direction (ATE 19.9 cm over 300 frames); the planned scan aims at views that pin the direction
// of travel down. Seed 0: a kitchen. Not every room holds at this size: seed 4 (an intermediate
// version of this scan: first 60 frames at 320x240 0.83 cm ATE, 4.04 cm max; README).
TEST(SynthTracking, ShortNoisyScanStaysWithinTwoCentimetres) {
    for (uint64_t seed : {0ULL, 1ULL}) {
        int lost = 0;
        const recon::TrajectoryErrors e = TrackScan(seed, 60, &lost);
        EXPECT_LT(e.ate_rmse, 0.02) << "seed " << seed;
        EXPECT_LT(e.ate_max, 0.04) << "seed " << seed;
        EXPECT_LE(lost, 2) << "seed " << seed;
    }
}

}  // namespace

namespace {

// The scans the cases below were found on: views planned every second as offsets from the
// walking direction, and big rooms subsampled to cover the round.
synth::TrajectoryOptions HeadingRelativeScan() {
    synth::TrajectoryOptions o;
    o.knots_per_second = 1;
    o.view_yaw = synth::ViewYaw::kHeading;
    o.max_frame_skip = 0;
    return o;
}

// Camera-position errors (m, the first pose given) over the first `frames` frames of seed
// `seed`'s heading-relative scan at 640x480, tracked at 320x240: with `noise` the depth `utto
// reconstruct` sees (sensor noise, millimetre PNG), else ideal depth in millimetres cut at 5 m.
std::vector<double> ScanErrors(uint64_t seed, int frames, bool noise,
                               const recon::TrackerConfig& config = {},
                               const synth::TrajectoryOptions& scan = HeadingRelativeScan()) {
    synth::RoomOptions ro;
    ro.seed = seed;
    ro.generator = 1;  // the rooms whose scans these cases were found on
    const synth::Room room = synth::GenerateRoom(ro);
    const synth::Trajectory traj = synth::MakeTrajectory(room, scan, seed);
    const render::PinholeIntrinsics kc;
    const render::DepthRenderer renderer(room.mesh);
    const recon::Intrinsics k{kc.fx, kc.fy, kc.cx, kc.cy, kc.width, kc.height};
    recon::DenseTracker tracker(config, k);
    std::vector<double> errors;
    for (int f = 0; f < frames; ++f) {
        const auto& pose = traj.poses[static_cast<size_t>(f)];
        const render::DepthFrame ideal = renderer.Render(pose, kc);
        recon::DepthImage d{kc.width, kc.height,
                            noise ? synth::ApplySensorNoise(ideal, synth::SensorNoise{}, seed,
                                                            static_cast<uint64_t>(f))
                                  : ideal.depth};
        for (float& z : d.depth) z = !noise && z > 5.0f ? 0.0f : std::round(z * 1000.0f) / 1000.0f;
        const recon::FrameResult r = tracker.Process(d);
        errors.push_back(((traj.poses[0] * r.pose).translation() - pose.translation()).norm());
    }
    return errors;
}

double NoiseFreeMaxDrift(uint64_t seed, int frames) {
    const std::vector<double> e = ScanErrors(seed, frames, false);
    return *std::max_element(e.begin(), e.end());
}

}  // namespace

// Seed 4, frames 0-84 (a living room walked sideways past furniture, 4-5 cm between frames):
// without any noise the tracker drifted 7.3 cm by frame 84 because the 2x2 pyramid blocks were
// handed to their top-left pixel (silhouettes shifted by half a fine pixel in the tracking image,
// not in the model). With symmetric downsampling it stays within 2 cm (1.65 cm at frame 84).
TEST(SynthTracking, NoiseFreeSidewaysStretchDoesNotDrift) {
    EXPECT_LT(NoiseFreeMaxDrift(4, 85), 0.03);
}

TEST(TrackerConfig, HoldReleaseIsOffOrAtLeastOne) {
    recon::TrackerConfig c;
    c.hold_release_rmse = 0.0;
    EXPECT_NO_THROW(c.Validate());
    c.hold_release_rmse = 0.5;  // would release every hold
    EXPECT_THROW(c.Validate(), utto::core::ConfigError);
}

// Seed 0, frames 121-126: a corner seen at a grazing angle reads as degenerate on the smooth
// normals, and a guard that holds the directions the data constrain drifts (the rmse of the held
// fit grows). With the default ratio the guard holds nothing there; at twice the default (0.01)
// it holds in this stretch and is 8.9 cm off by frame 131, and releasing the holds the data
// contradict keeps it at 3.1 cm.
TEST(SynthTracking, ContradictedHoldIsReleased) {
    recon::TrackerConfig with, without;
    with.icp.degeneracy_ratio = without.icp.degeneracy_ratio = 0.01;
    without.hold_release_rmse = 0.0;
    const double released = ScanErrors(0, 132, true, with).back(),
                 held = ScanErrors(0, 132, true, without).back();
    EXPECT_LT(released, 0.04) << "held " << held;
    EXPECT_GT(held, 2.0 * released) << "released " << released;
}

// Seed 54 (the default scan), frame 86: a wall with a slatted radiator. ICP from a prediction
// 0.3 cm off converged 4.9 cm sideways into the next basin, and the frames after kept the error
// as velocity (15 cm ATE in `utto reconstruct`). Aligned again from the last pose, the frame
// finds the lower-rmse fit at the true pose.
TEST(SynthTracking, FarFitIsRestartedFromTheLastPose) {
    recon::TrackerConfig with, without;
    without.restart_jump = 0.0;
    const std::vector<double> restarted = ScanErrors(54, 92, true, with, {}),
                              kept = ScanErrors(54, 92, true, without, {});
    EXPECT_LT(*std::max_element(restarted.begin(), restarted.end()), 0.02);
    EXPECT_GT(kept.back(), 0.1) << "restarted " << restarted.back();
}

TEST(TrackerConfig, RestartJumpIsOffOrPositive) {
    recon::TrackerConfig c;
    c.restart_jump = 0.0;
    EXPECT_NO_THROW(c.Validate());
    c.restart_jump = -0.01;
    EXPECT_THROW(c.Validate(), utto::core::ConfigError);
}

TEST(TrackerConfig, VelocityUpdateLimitsAreOffOrPositive) {
    recon::TrackerConfig c;
    EXPECT_EQ(c.velocity_update_limit, 0.0);  // off by default: the velocity is the last step
    EXPECT_EQ(c.angular_velocity_update_limit_deg, 0.0);
    c.velocity_update_limit = 0.01;
    c.angular_velocity_update_limit_deg = 1.5;
    EXPECT_NO_THROW(c.Validate());
    c.velocity_update_limit = -0.01;
    try {
        c.Validate();
        ADD_FAILURE() << "a negative velocity_update_limit was accepted";
    } catch (const utto::core::ConfigError& e) {
        EXPECT_NE(std::string(e.what()).find("tracker.velocity_update_limit"), std::string::npos)
            << e.what();
    }
    c.velocity_update_limit = 0.01;
    c.angular_velocity_update_limit_deg = -1.0;
    EXPECT_THROW(c.Validate(), utto::core::ConfigError);
}

// Re-acquisition: the sensor walks at 5 cm a frame, returns nothing for six frames while the
// walker stops, then sees the room again from where it stopped. The constant-velocity prediction
// has run 30 cm ahead by then; from the last tracked pose the tracker finds the room again, and
// without re-acquisition every later fit is an implausible change of velocity (the loss lasts).
TEST(SynthTracking, ReacquiresAfterLostFramesWhenTheMotionChanged) {
    const KitchenCamera cam;
    const Eigen::Isometry3d& start = cam.start;
    const Eigen::Vector3d step = 0.05 * (start.linear() * Eigen::Vector3d::UnitX());  // sideways
    const auto run = [&](bool reacquire, int* lost_after) {
        recon::TrackerConfig cfg;
        cfg.reacquire = reacquire;
        recon::DenseTracker tracker(cfg, cam.k);
        *lost_after = 0;
        double worst = 0.0;
        for (int f = 0; f < 30; ++f) {
            Eigen::Isometry3d pose = start;
            pose.translation() += std::min(f, 8) * step;  // walks 8 frames, then stands
            recon::DepthImage d = cam.Frame(pose);
            if (f >= 9 && f < 15) std::fill(d.depth.begin(), d.depth.end(), 0.0f);  // no returns
            const recon::FrameResult r = tracker.Process(d);
            if (f >= 15) {
                *lost_after += r.tracked ? 0 : 1;
                if (r.tracked)  // the tracker's world is the first camera's frame
                    worst = std::max(
                        worst,
                        (r.pose.translation() - (start.inverse() * pose).translation()).norm());
            }
        }
        return worst;
    };
    int lost_with = 0, lost_without = 0;
    const double worst = run(true, &lost_with);
    run(false, &lost_without);
    EXPECT_EQ(lost_with, 0);
    EXPECT_LT(worst, 0.005);
    EXPECT_GE(lost_without, 10);
}

// The velocity update limit on a walk that stops dead: 2 cm a frame sideways for eight frames,
// then standing. The first standing frame departs 2 cm from the velocity: with a 1 cm limit it is
// marked, the velocity follows by 1 cm, the next prediction is 1 cm ahead and ICP still finds the
// camera; the steady walk before is never marked. Without the limit nothing is.
TEST(SynthTracking, AStopIsFollowedByTheVelocityLimitAndStillTracked) {
    const KitchenCamera cam;
    const Eigen::Isometry3d& start = cam.start;
    const Eigen::Vector3d step = 0.02 * (start.linear() * Eigen::Vector3d::UnitX());
    const auto run = [&](double limit, std::vector<int>* limited, int* lost) {
        recon::TrackerConfig cfg;
        cfg.velocity_update_limit = limit;
        cfg.angular_velocity_update_limit_deg = limit > 0 ? 1.5 : 0.0;
        recon::DenseTracker tracker(cfg, cam.k);
        double worst = 0.0;
        *lost = 0;
        for (int f = 0; f < 16; ++f) {
            Eigen::Isometry3d pose = start;
            pose.translation() += std::min(f, 8) * step;
            const recon::FrameResult r = tracker.Process(cam.Frame(pose));
            if (r.velocity_limited) limited->push_back(f);
            *lost += r.tracked ? 0 : 1;
            worst = std::max(
                worst, (r.pose.translation() - (start.inverse() * pose).translation()).norm());
        }
        return worst;
    };
    std::vector<int> with, without;
    int lost_with = 0, lost_without = 0;
    const double worst = run(0.01, &with, &lost_with);
    run(0.0, &without, &lost_without);
    ASSERT_FALSE(with.empty());
    EXPECT_EQ(with.front(), 9);  // the first standing frame
    EXPECT_LE(with.back(), 10);  // the velocity is within the limit of standing one frame later
    EXPECT_TRUE(without.empty());
    EXPECT_EQ(lost_with, 0);
    EXPECT_EQ(lost_without, 0);
    EXPECT_LT(worst, 0.005);
}

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <numbers>

#include "utto/core/error.hpp"
#include "utto/render/camera.hpp"
#include "utto/render/depth_renderer.hpp"
#include "utto/synth/trajectory.hpp"

namespace {

using namespace utto::synth;

double DistanceToOutline(const Room& room, const Eigen::Vector2d& p) {
    double best = 1e9;
    const auto& o = room.outline;
    for (size_t k = 0; k < o.size(); ++k) {
        const Eigen::Vector2d a = o[k], b = o[(k + 1) % o.size()];
        const double t = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
        best = std::min(best, (a + t * (b - a) - p).norm());
    }
    return best;
}

TEST(Trajectory, LookRotationUsesOpenCvAxes) {
    const Eigen::Matrix3d R = LookRotation(0.0, 0.0, 0.0);
    EXPECT_TRUE(R.col(2).isApprox(Eigen::Vector3d(1, 0, 0)));   // z forward
    EXPECT_TRUE(R.col(1).isApprox(Eigen::Vector3d(0, 0, -1)));  // y down
    EXPECT_TRUE(R.col(0).isApprox(Eigen::Vector3d(0, -1, 0)));  // x right
    const Eigen::Matrix3d Q = LookRotation(1.0, -0.4, 0.2);
    EXPECT_NEAR(Q.determinant(), 1.0, 1e-12);
    EXPECT_TRUE((Q.transpose() * Q).isIdentity(1e-12));
    EXPECT_NEAR(Q.col(2).z(), std::sin(-0.4), 1e-12);
}

// Over several rooms: the camera stays in the height band, inside the room, clear of walls and
// furniture, and moves and turns like a hand-held scan.
TEST(Trajectory, SmoothFreeWalkInsideTheRoom) {
    TrajectoryOptions opt;
    opt.frames = 120;
    for (uint64_t seed = 0; seed < 10; ++seed) {
        RoomOptions ro;
        ro.seed = seed;
        const Room room = GenerateRoom(ro);
        const Trajectory t = MakeTrajectory(room, opt, seed);
        ASSERT_EQ(t.poses.size(), 120U);
        ASSERT_GE(t.frame_skip, 1);
        const double dt = t.frame_skip / opt.fps;
        double max_speed = 0.0, max_turn = 0.0, sum_turn = 0.0;
        for (size_t f = 0; f < t.poses.size(); ++f) {
            const Eigen::Isometry3d& p = t.poses[f];
            const Eigen::Vector3d c = p.translation();
            EXPECT_GE(c.z(), opt.min_height_m - 1e-9);
            EXPECT_LE(c.z(), opt.max_height_m + 1e-9);
            ASSERT_TRUE(InsidePolygon(room.outline, c.x(), c.y())) << "seed " << seed;
            // Crowded rooms relax the clearances down to 0.35 m (walls) and 0.2 m (furniture).
            EXPECT_GE(DistanceToOutline(room, c.head<2>()), 0.35 - 0.05) << "seed " << seed;
            for (const RoomObject& o : room.objects) {
                if (o.structural) continue;
                const Eigen::Vector2d d = c.head<2>() - o.center.head<2>();
                const double lx =
                    std::abs(std::cos(o.yaw) * d.x() + std::sin(o.yaw) * d.y()) - 0.5 * o.size.x();
                const double ly =
                    std::abs(-std::sin(o.yaw) * d.x() + std::cos(o.yaw) * d.y()) - 0.5 * o.size.y();
                ASSERT_GE(Eigen::Vector2d(std::max(lx, 0.0), std::max(ly, 0.0)).norm(), 0.2 - 0.05)
                    << "seed " << seed << " frame " << f << " near " << o.category;
            }
            EXPECT_NEAR(p.linear().determinant(), 1.0, 1e-9);
            EXPECT_GT(p.linear().col(2).z(),
                      std::sin(-50.0 * std::numbers::pi / 180.0));  // not looking at the floor only
            if (f == 0) continue;
            const Eigen::Isometry3d rel = t.poses[f - 1].inverse() * p;
            max_speed = std::max(max_speed, rel.translation().norm() / dt);
            const double turn = Eigen::AngleAxisd(rel.linear()).angle() / dt;
            max_turn = std::max(max_turn, turn);
            sum_turn += turn;
            EXPECT_NEAR(t.timestamps[f] - t.timestamps[f - 1], dt, 1e-9);
        }
        EXPECT_LT(max_speed, 0.6) << "seed " << seed;  // m/s, walking
        EXPECT_LT(max_turn, 110.0 * std::numbers::pi / 180.0)
            << "seed " << seed;  // rad/s, hand-held
        EXPECT_LT(sum_turn / 119.0, 45.0 * std::numbers::pi / 180.0) << "seed " << seed;
        EXPECT_GT(t.path_length_m, 3.0);
    }
}

// Seed 266 is a bathroom too crowded for a walk: the camera turns on the spot at its freest
// place, still inside the room and outside every piece of furniture.
TEST(Trajectory, CrowdedRoomFallsBackToAScanOnTheSpot) {
    RoomOptions ro;
    ro.seed = 266;
    const Room room = GenerateRoom(ro);
    TrajectoryOptions opt;
    opt.frames = 60;
    const Trajectory t = MakeTrajectory(room, opt, 266);
    EXPECT_LT(t.path_length_m, 2.0);
    for (const Eigen::Isometry3d& p : t.poses) {
        const Eigen::Vector3d c = p.translation();
        ASSERT_TRUE(InsidePolygon(room.outline, c.x(), c.y()));
        for (const RoomObject& o : room.objects) {
            if (o.structural) continue;
            const Eigen::Vector2d d = c.head<2>() - o.center.head<2>();
            const double lx =
                std::abs(std::cos(o.yaw) * d.x() + std::sin(o.yaw) * d.y()) - 0.5 * o.size.x();
            const double ly =
                std::abs(-std::sin(o.yaw) * d.x() + std::cos(o.yaw) * d.y()) - 0.5 * o.size.y();
            ASSERT_GT(std::max(lx, ly), 0.0) << o.category;
        }
    }
}

TEST(Trajectory, DeterministicAndValidated) {
    RoomOptions ro;
    ro.seed = 4;
    const Room room = GenerateRoom(ro);
    TrajectoryOptions opt;
    opt.frames = 10;
    const Trajectory a = MakeTrajectory(room, opt, 4), b = MakeTrajectory(room, opt, 4);
    for (size_t f = 0; f < a.poses.size(); ++f)
        EXPECT_TRUE(a.poses[f].matrix() == b.poses[f].matrix());
    opt.frames = 0;
    EXPECT_THROW(MakeTrajectory(room, opt, 4), utto::core::ConfigError);
    opt.frames = 10;
    opt.knots_per_second = 0;
    EXPECT_THROW(MakeTrajectory(room, opt, 4), utto::core::ConfigError);
}

// Finer view planning (knots_per_second = 3): the same walk, knots a third as far apart (the
// planner's own rules, the still start and the yaw step bound, are tested on PlanKnots).
TEST(Trajectory, FinerKnotsKeepTheWalk) {
    RoomOptions ro;
    ro.seed = 4;
    const Room room = GenerateRoom(ro);
    TrajectoryOptions coarse, fine;
    coarse.frames = fine.frames = 60;
    coarse.knots_per_second = 1;
    fine.knots_per_second = 3;
    const Trajectory c = MakeTrajectory(room, coarse, 4), f = MakeTrajectory(room, fine, 4);
    ASSERT_EQ(c.frame_skip, f.frame_skip);
    EXPECT_NEAR(f.view_knot_frames, c.view_knot_frames / 3.0, 0.5);
    ASSERT_EQ(f.poses.size(), c.poses.size());
    for (size_t k = 0; k < f.poses.size(); ++k)
        EXPECT_LT((f.poses[k].translation() - c.poses[k].translation()).norm(), 1e-9)
            << "frame " << k;
}

// Compass-direction planning (the default): a knot moves the view one 15 deg step, so the camera
// yaws at most 3 deg a frame (15 Hz) plus the look-around sinusoid's rate (15 deg amplitude, period
// >= 10 s: 0.63 deg a frame), however the walk turns. Offsets from the walking direction add the
// walk's own turn (up to 2.7 deg a frame) to that: the scan of at least one of these rooms turns
// faster than the bound, which is what panned seed 43's camera across 16 blank frames.
TEST(Trajectory, WorldYawBoundsTheCamerasTurn) {
    const auto max_yaw_rate = [](uint64_t seed, ViewYaw mode) {
        RoomOptions ro;
        ro.seed = seed;
        const Room room = GenerateRoom(ro);
        TrajectoryOptions opt;
        opt.frames = 150;
        opt.view_yaw = mode;
        const Trajectory t = MakeTrajectory(room, opt, seed);
        EXPECT_LE(t.frame_skip, 2);
        double worst = 0.0;
        for (size_t f = 1; f < t.poses.size(); ++f) {
            const Eigen::Vector3d a = t.poses[f - 1].linear().col(2),
                                  b = t.poses[f].linear().col(2);
            const double d = std::remainder(std::atan2(b.y(), b.x()) - std::atan2(a.y(), a.x()),
                                            2.0 * std::numbers::pi);
            worst = std::max(worst, std::abs(d) * 180.0 / std::numbers::pi * 2.0 /
                                        t.frame_skip);  // deg per 15 Hz frame
        }
        return worst;
    };
    double heading_worst = 0.0;
    for (uint64_t seed : {0ULL, 3ULL, 7ULL, 43ULL}) {
        EXPECT_LT(max_yaw_rate(seed, ViewYaw::kWorld), 3.0 + 0.63 + 0.05) << "seed " << seed;
        heading_worst = std::max(heading_worst, max_yaw_rate(seed, ViewYaw::kHeading));
    }
    EXPECT_GT(heading_worst, 3.0 + 0.63 + 0.05);
}

// Big rooms: frames at most 2 sensor frames apart (15 Hz) and the walk at its speed over part of
// the round; without the cap the frames cover 90% of the round. Seed 43's round is 14.8 m.
TEST(Trajectory, BigRoomsAreWalkedInPartAtFifteenHertz) {
    RoomOptions ro;
    ro.seed = 43;
    const Room room = GenerateRoom(ro);
    TrajectoryOptions capped, uncapped;
    capped.frames = uncapped.frames = 300;
    uncapped.max_frame_skip = 0;
    const Trajectory c = MakeTrajectory(room, capped, 43), u = MakeTrajectory(room, uncapped, 43);
    ASSERT_GT(c.path_length_m, 12.0);
    EXPECT_EQ(c.frame_skip, 2);
    EXPECT_GE(u.frame_skip, 4);
    EXPECT_NEAR(u.walked_length_m, 0.9 * u.path_length_m, 1e-6);
    const double seconds = c.timestamps.back() - c.timestamps.front();
    EXPECT_NEAR(seconds, 299 * 2 / 30.0, 1e-9);
    // 0.3 m/s on the clock that ramps up over the first 2 s.
    EXPECT_NEAR(c.walked_length_m, capped.speed_mps * (seconds - 1.0), 1e-6);
    double walked = 0.0;
    for (size_t f = 1; f < c.poses.size(); ++f)
        walked += (c.poses[f].translation() - c.poses[f - 1].translation()).head<2>().norm();
    EXPECT_NEAR(walked, c.walked_length_m, 0.15 * c.walked_length_m);
    TrajectoryOptions bad;
    bad.max_frame_skip = -1;
    EXPECT_THROW(bad.Validate(), utto::core::ConfigError);
}

// Long scans walk whole rounds and end where they started (the revisits loop closure needs);
// a part round stays the default below 1000 frames and can be asked for at any length.
TEST(Trajectory, LongScansWalkClosedRounds) {
    RoomOptions ro;
    ro.seed = 0;
    const Room room = GenerateRoom(ro);
    TrajectoryOptions o;
    o.frames = 1000;
    o.plan_views = false;  // the walk alone
    const Trajectory t = MakeTrajectory(room, o, 0);
    ASSERT_TRUE(t.Closed());
    ASSERT_GE(t.rounds, 1);
    EXPECT_LE(t.frame_skip, 2);
    EXPECT_NEAR(t.walked_length_m, t.rounds * t.path_length_m, 1e-6);
    // The walk at 0.3 m/s and 15 Hz would walk 999 / 15 x 0.3 m less the ramp: the rounds are the
    // nearest whole number of it.
    EXPECT_LE(std::abs(t.rounds * t.path_length_m - 0.3 * (999.0 / 15.0 - 1.0)),
              0.5 * t.path_length_m + 0.3);
    const Eigen::Vector3d first = t.poses.front().translation(),
                          last = t.poses.back().translation();
    // Back where it started, but for the walk's 5 cm surge along the path (heights follow their
    // own sinusoid).
    EXPECT_LT((first - last).head<2>().norm(), 0.055);
    TrajectoryOptions part = o;
    part.walk = WalkShape::kPart;
    const Trajectory p = MakeTrajectory(room, part, 0);
    EXPECT_FALSE(p.Closed());
    EXPECT_EQ(p.rounds, 0);
    EXPECT_NEAR(p.walked_length_m, 0.9 * p.path_length_m, 1e-6);
    TrajectoryOptions short_closed;
    short_closed.frames = 300;
    short_closed.plan_views = false;
    EXPECT_FALSE(MakeTrajectory(room, short_closed, 0).Closed());  // auto: a part round
    short_closed.walk = WalkShape::kClosed;
    const Trajectory sc = MakeTrajectory(room, short_closed, 0);
    EXPECT_TRUE(sc.Closed());
    EXPECT_EQ(sc.rounds, 1);
    EXPECT_LT((sc.poses.front().translation() - sc.poses.back().translation()).head<2>().norm(),
              0.055);
}

}  // namespace

// A careful operator starts looking at structure, not at a bare wall (or a wall and the floor):
// in at least nine of ten rooms the surface normals seen in frame 0 span all three directions, so
// depth alone pins the translation down (smallest eigenvalue of the normals' mean outer product
// > 0.01). Known exception: seed 6, a 3.7 m bathroom (wall, curtain and cabinet sides, 0.0006).
TEST(Trajectory, FirstViewIsNotABareWall) {
    int constrained = 0;
    for (uint64_t seed = 0; seed < 10; ++seed) {
        RoomOptions ro;
        ro.seed = seed;
        const Room room = GenerateRoom(ro);
        TrajectoryOptions opt;
        opt.frames = 300;
        const Trajectory t = MakeTrajectory(room, opt, seed);
        const utto::render::DepthRenderer renderer(room.mesh);
        const utto::render::PinholeIntrinsics k =
            utto::render::PinholeIntrinsics{}.Resized(160, 120);
        const utto::render::DepthFrame f = renderer.Render(t.poses[0], k, 4.5);
        auto point = [&](int u, int v) {
            const double z = f.depth[static_cast<size_t>(v * k.width + u)];
            return Eigen::Vector3d((u - k.cx) / k.fx * z, (v - k.cy) / k.fy * z, z);
        };
        Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
        int n = 0;
        for (int v = 1; v + 1 < k.height; ++v) {
            for (int u = 1; u + 1 < k.width; ++u) {
                const Eigen::Vector3d p = point(u, v);
                const Eigen::Vector3d du = point(u + 1, v) - point(u - 1, v),
                                      dv = point(u, v + 1) - point(u, v - 1);
                if (p.z() <= 0 || point(u + 1, v).z() <= 0 || point(u - 1, v).z() <= 0 ||
                    point(u, v + 1).z() <= 0 || point(u, v - 1).z() <= 0 ||
                    du.norm() > 0.1 * p.z() || dv.norm() > 0.1 * p.z())
                    continue;
                const Eigen::Vector3d nrm = du.cross(dv).normalized();
                scatter += nrm * nrm.transpose();
                ++n;
            }
        }
        ASSERT_GT(n, 1000) << "seed " << seed;
        const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(scatter / n);
        constrained += es.eigenvalues()(0) > 0.01 ? 1 : 0;
    }
    EXPECT_GE(constrained, 9);
}

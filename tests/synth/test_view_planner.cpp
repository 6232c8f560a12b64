// The scan planner's observability of a view (src/synth/src/view_planner.hpp) against cases whose
// answer is known: a wall and a floor leave the translation along their intersection free, so a
// walk along the wall scores 0 there while a walk towards it does not; a box standing on the floor
// pins the sideways translation down.
#include <gtest/gtest.h>

#include <numbers>

#include "utto/synth/mesh_builder.hpp"
#include "utto/synth/trajectory.hpp"
#include "view_planner.hpp"

namespace {

using namespace utto::synth;

utto::core::Scene WallAndFloor(bool with_box) {
    MeshBuilder mb(0.25);
    mb.SetLabel(2, 1);
    mb.AddQuad({-6, -2, 0}, {12, 0, 0}, {0, 8, 0}, {0, 0, 1});  // floor z = 0
    mb.SetLabel(1, 2);
    mb.AddQuad({-6, 3, 0}, {12, 0, 0}, {0, 0, 3}, {0, -1, 0});  // wall y = 3, facing -y
    if (with_box) {
        mb.SetLabel(3, 3);
        mb.AddBox({0.3, 1.8, 0.0}, {0.9, 2.4, 0.9}, false);  // a cabinet in front of the wall
    }
    return mb.Build();
}

Eigen::Isometry3d CameraLookingAtTheWall() {
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() = LookRotation(0.5 * std::numbers::pi, -20.0 * std::numbers::pi / 180.0, 0.0);
    pose.translation() = Eigen::Vector3d(0, 0, 1.4);
    return pose;
}

detail::ViewScore Score(bool with_box, const Eigen::Vector3d& world_motion) {
    const utto::render::DepthRenderer renderer(WallAndFloor(with_box));
    const Eigen::Isometry3d pose = CameraLookingAtTheWall();
    return detail::ViewObservability(renderer, pose, 6.0, pose.linear().transpose() * world_motion);
}

TEST(ViewPlanner, WalkAlongAWallIsUnobservableWalkTowardsItIsNot) {
    const detail::ViewScore along = Score(false, {1, 0, 0}), towards = Score(false, {0, 1, 0});
    EXPECT_LT(along.all, 1e-6);
    EXPECT_LT(along.motion, 1e-6);    // x slides along the wall-floor line
    EXPECT_GT(towards.motion, 0.01);  // the wall's normal
}

TEST(ViewPlanner, ABoxPinsTheSidewaysTranslation) {
    const detail::ViewScore bare = Score(false, {1, 0, 0}), box = Score(true, {1, 0, 0});
    EXPECT_GT(box.motion, 1e-3);
    EXPECT_GT(box.motion, 100.0 * bare.motion);
    EXPECT_GE(box.motion, box.all - 1e-12);  // one direction is never worse than the worst one
}

TEST(ViewPlanner, ReturnsTheRenderedPoints) {
    const utto::render::DepthRenderer renderer(WallAndFloor(false));
    std::vector<Eigen::Vector3d> points;
    detail::ViewObservability(renderer, CameraLookingAtTheWall(), 6.0, Eigen::Vector3d::Zero(),
                              &points);
    ASSERT_GT(points.size(), 1000U);
    for (const Eigen::Vector3d& p : points) {
        const bool on_floor = std::abs(p.z()) < 1e-4, on_wall = std::abs(p.y() - 3.0) < 1e-4;
        ASSERT_TRUE(on_floor || on_wall) << p.transpose();
    }
}

// A close-up: 0.3 m from the wall the sensor returns nothing (under its 0.4 m range), at 0.8 m
// every ray is within 1 m; at 3 m none is.
TEST(ViewPlanner, CloseUpsAreMarkedNear) {
    const utto::render::DepthRenderer renderer(WallAndFloor(false));
    auto at = [&](double distance) {
        Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
        pose.linear() = LookRotation(0.5 * std::numbers::pi, 0.0, 0.0);
        pose.translation() = Eigen::Vector3d(0, 3.0 - distance, 1.5);
        return detail::ViewObservability(renderer, pose, 6.0);
    };
    const detail::ViewScore touching = at(0.3), close = at(0.8), far = at(3.0);
    EXPECT_EQ(touching.all, 0.0);
    EXPECT_GT(close.near, 0.95);
    EXPECT_EQ(far.near, 0.0);
}

// With `yaw_wraps` the last yaw candidate neighbours the first: a good view three steps away
// across the wrap is reached at once; without it the walk has to go the long way round.
TEST(ViewPlanner, YawWrapsRoundTheCircle) {
    const int n_yaw = 24, n_pitch = 1;
    const size_t knots = 3, nc = n_yaw;
    std::vector<double> obs(knots * nc, 0.1);
    obs[1] = 2.0;                                               // knot 0: yaw 1 is best
    for (size_t k = 1; k < knots; ++k) obs[k * nc + 22] = 2.0;  // then only yaw 22
    const std::vector<std::vector<int64_t>> cells(knots * nc);
    const std::vector<size_t> wrapped = detail::PlanKnots(obs, cells, knots, n_yaw, n_pitch, true);
    EXPECT_EQ(wrapped, (std::vector<size_t>{1, 22, 22}));
    const std::vector<size_t> flat = detail::PlanKnots(obs, cells, knots, n_yaw, n_pitch, false);
    EXPECT_NE(flat, wrapped);  // 1 -> 22 is 21 steps without the wrap
}

// The first `still_knots` keep the first knot's view (the operator starts from rest), and a
// knot moves at most `max_yaw_steps`: with one step per knot a good view two steps away is
// reached one knot later than with two.
TEST(ViewPlanner, StartStaysStillAndYawStepsAreBounded) {
    const int n_yaw = 24, n_pitch = 1;
    const size_t knots = 6, nc = n_yaw;
    std::vector<double> obs(knots * nc, 0.1);
    obs[5] = 2.0;                                              // knot 0: yaw 5 is best
    for (size_t k = 1; k < knots; ++k) obs[k * nc + 7] = 2.0;  // then only yaw 7
    const std::vector<std::vector<int64_t>> cells(knots * nc);
    const auto free_start = detail::PlanKnots(obs, cells, knots, n_yaw, n_pitch, true, 1, 1.0, 0);
    EXPECT_EQ(free_start, (std::vector<size_t>{5, 6, 7, 7, 7, 7}));
    const auto two_steps = detail::PlanKnots(obs, cells, knots, n_yaw, n_pitch, true, 2, 1.0, 0);
    EXPECT_EQ(two_steps, (std::vector<size_t>{5, 7, 7, 7, 7, 7}));
    // Held still for three knots, the plan starts where the stretch after the start is good.
    const auto still_start = detail::PlanKnots(obs, cells, knots, n_yaw, n_pitch, true, 1, 1.0, 3);
    EXPECT_EQ(still_start[0], still_start[1]);
    EXPECT_EQ(still_start[1], still_start[2]);
    EXPECT_EQ(still_start, (std::vector<size_t>{7, 7, 7, 7, 7, 7}));
}

}  // namespace

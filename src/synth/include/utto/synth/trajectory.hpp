#pragma once
// A hand-held scan of a room: a smooth closed walk through the free floor space (clear of walls
// and furniture) at 1.2-1.7 m height, looking into the room (never along a bare wall at the start)
// and around it with realistic angular speed, starting from rest. Frames are a 30 Hz stream
// subsampled so that the requested number of frames covers 90% of one walk round (the walking
// speed is adjusted to the rounded frame skip; the scan stops short of its start), but at most
// max_frame_skip times: in bigger rooms the walk keeps its speed and covers part of the round.
// Long scans (1000 frames or more by default, WalkShape) walk whole rounds instead and end where
// they started: the revisits are what loop closure is developed on.
// The view direction aims at structure that pins the motion down and at surfaces not yet seen
// (view_planner.hpp).

#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "utto/synth/room.hpp"

namespace utto::synth {

/// What the view planner's yaw candidates are fixed to.
enum class ViewYaw {
    kWorld,    ///< compass directions: the yaw-step bound limits the camera's own turn (default)
    kHeading,  ///< offsets from the walking direction
};

/// How much of the walk round the frames cover.
enum class WalkShape {
    kAuto,    ///< kClosed from kClosedWalkFrames frames on, else kPart (default)
    kPart,    ///< 90% of one round, stopping short of the start
    kClosed,  ///< whole rounds at walking speed (at least one), ending where the scan started
};

/// "auto", "part" or "closed".
std::string WalkShapeName(WalkShape shape);

/// From this many frames on, WalkShape::kAuto walks closed rounds.
inline constexpr int kClosedWalkFrames = 1000;

struct TrajectoryOptions {
    int frames = 300;           ///< frames to return
    double fps = 30.0;          ///< sensor frame rate of the underlying stream
    double speed_mps = 0.3;     ///< walking speed (adjusted so the frames cover one round)
    double min_height_m = 1.2;  ///< camera height band
    double max_height_m = 1.7;
    double wall_clearance_m = 0.6;     ///< path distance to walls, at least
    double object_clearance_m = 0.35;  ///< path distance to furniture footprints, at least
    /// Mean view direction left of the walking direction: the walk runs counter-clockwise, so
    /// the camera looks into the room, across it at the furniture and the far corners.
    double view_offset_deg = 90.0;
    /// Aim like a careful operator: the view turns (24 yaws 15 deg apart, the full circle, x 5
    /// pitch offsets 12 deg apart; bounded steps per knot, smoothly) towards directions whose
    /// depth constrains tracking best.
    bool plan_views = true;
    /// View-planning knots per second (times the slow-down of big rooms). 1: a knot a second,
    /// each candidate scored at the knot and half a knot either side. 3 (default):
    /// a knot every 5 frames at 15 Hz, scored at the knot, one 15 deg yaw step per knot, the first
    /// view kept while the operator starts; it sees every view a pan passes through.
    int knots_per_second = 3;
    /// Candidate view directions as compass directions (default) or as offsets from the walking
    /// direction. Relative to the heading, a corner of the walk spent the yaw-step bound on
    /// following the walk and panned across blank walls.
    ViewYaw view_yaw = ViewYaw::kWorld;
    /// At most this many sensor frames between two returned frames (0: no cap). 2 (default):
    /// 15 Hz, 2-2.6 cm of walk per frame.
    int max_frame_skip = 2;
    WalkShape walk = WalkShape::kAuto;
    double yaw_sweep_deg = 15.0;   ///< amplitude of the look-around about the view direction
    double pitch_deg = -10.0;      ///< mean pitch (negative: looking down)
    double pitch_sweep_deg = 8.0;  ///< slow sinusoid on top of the planned pitch (-24..+24 deg)
    double roll_deg = 3.0;
    /// Throws ConfigError naming the field and the bound.
    void Validate() const;
};

struct Trajectory {
    std::vector<Eigen::Isometry3d> poses;  ///< camera-to-world, OpenCV axes
    std::vector<double> timestamps;        ///< seconds
    int frame_skip = 1;                    ///< sensor frames between two returned frames
    double path_length_m = 0.0;            ///< length of one walk round
    double walked_length_m = 0.0;          ///< walked from the first frame to the last
    int rounds = 0;  ///< whole rounds walked, ending at the start (WalkShape); 0: a part round
    [[nodiscard]] bool Closed() const { return rounds > 0; }
    int view_knot_frames = 0;  ///< frames between two view-planning knots
};

/// The scan of `room` (deterministic in `seed`). Throws Error when no free walk exists.
Trajectory MakeTrajectory(const Room& room, const TrajectoryOptions& options, uint64_t seed);

/// Camera-to-world rotation (OpenCV axes) looking along yaw/pitch (rad, Z up) with roll.
Eigen::Matrix3d LookRotation(double yaw, double pitch, double roll);

}  // namespace utto::synth

#pragma once
// utto_synth in one include: labelled rooms, trajectories, depth rendering and sensor noise.
//
//   synth::RoomOptions ro;  ro.seed = 100042;                 // train split: 100000-199999
//   const synth::Room room = synth::GenerateRoom(ro);           // mesh with "label"/"instance"
//   const synth::Trajectory traj = synth::MakeTrajectory(room, {}, ro.seed);
//   const synth::DepthRenderer renderer(room.mesh);
//   const synth::PinholeIntrinsics k;                           // ScanNet 640x480, f = 577.6
//   const synth::DepthFrame ideal = renderer.Render(traj.poses[0], k);  // + per-pixel labels
//   const std::vector<float> depth = synth::ApplySensorNoise(ideal, {}, ro.seed, 0);

#include "utto/render/camera.hpp"
#include "utto/render/depth_renderer.hpp"
#include "utto/synth/labels.hpp"
#include "utto/synth/observable_surface.hpp"
#include "utto/synth/room.hpp"
#include "utto/synth/sensor_noise.hpp"
#include "utto/synth/trajectory.hpp"

#pragma once
// The privacy audit's RGB frames (docs/privacy.md): what a colour camera beside the depth camera
// would have seen of a SynthRooms room, its text legible. They exist only so that the audit has
// the RGB row of its table; no other command reads them.

#include <Eigen/Geometry>

#include "utto/render/camera.hpp"
#include "utto/render/depth_renderer.hpp"
#include "utto/render/top_view.hpp"
#include "utto/synth/room.hpp"

namespace utto::synth {

/// The frame from the camera-to-world `pose`: every object in a flat colour of its own (by its
/// instance), text items in their face colour with their print, shaded by the cosine of
/// incidence, `samples` x `samples` rays a pixel (1-4). `renderer` draws room.mesh.
render::Rgb8Image RenderAuditRgb(const Room& room, const render::DepthRenderer& renderer,
                                 const Eigen::Isometry3d& pose,
                                 const render::PinholeIntrinsics& intrinsics, int samples = 1);

/// The audit's colour camera: the depth camera's at twice its resolution (a colour camera beside
/// a depth camera has more pixels: ScanNet's 1296 x 968 against 640 x 480), at the same pose.
render::PinholeIntrinsics AuditRgbIntrinsics(const render::PinholeIntrinsics& depth);

}  // namespace utto::synth

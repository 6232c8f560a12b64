#pragma once
// Ray casting the TSDF's zero level set (KinectFusion's model prediction), seeded by an expected
// depth per pixel so each ray marches only a short interval around it.

#include <Eigen/Geometry>

#include "utto/recon/surface_maps.hpp"
#include "utto/recon/tsdf_volume.hpp"

namespace utto::recon {

/// Ray-casts `volume` from camera-to-world `pose`: for each pixel with a seed depth d, marches
/// z in [d - 1.2 tau, d + 1.5 tau] (tau = truncation) to the first + to - crossing. Returns world
/// vertices and normals (normals from the vertex map). Pixels without a seed or crossing are NaN.
SurfaceMap RaycastSeeded(const TsdfVolume& volume, const Intrinsics& k,
                         const Eigen::Isometry3d& pose, const DepthImage& seed);

}  // namespace utto::recon

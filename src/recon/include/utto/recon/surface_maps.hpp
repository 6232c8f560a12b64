#pragma once
// Vertex and normal maps: per-pixel 3-D points and normals of a depth image or of the ray-cast
// model, with NaN marking invalid pixels; pyramids for coarse-to-fine tracking.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "utto/recon/camera.hpp"

namespace utto::recon {

struct SurfaceMap {
    int width = 0, height = 0;
    std::vector<Eigen::Vector3f> vertices;  ///< NaN x when invalid
    std::vector<Eigen::Vector3f> normals;   ///< NaN x when invalid
    /// Optional (empty, or one per pixel): normals for ICP's degeneracy test only. The ray-cast
    /// model's come from the TSDF's gradient, which averages every frame fused there.
    std::vector<Eigen::Vector3f> smooth_normals;

    [[nodiscard]] bool Valid(size_t i) const {
        return !std::isnan(vertices[i].x()) && !std::isnan(normals[i].x());
    }
};

/// Halves a depth image: each output pixel averages the valid pixels of its 2x2 block that lie
/// within `max_diff` metres of the block's first valid pixel (keeps edges sharp).
DepthImage DownsampleDepth(const DepthImage& depth, float max_diff = 0.03f);

/// Edge-preserving smoothing of a depth image (KinectFusion's bilateral filter): Gaussian in the
/// image plane (sigma_px) times Gaussian in depth (sigma_depth, metres); invalid pixels stay
/// invalid.
DepthImage BilateralFilterDepth(const DepthImage& depth, int radius = 2, float sigma_px = 1.5f,
                                float sigma_depth = 0.03f);

/// Back-projects a depth image to camera-frame vertices and estimates normals from the
/// neighbouring vertices (central differences), oriented towards the camera.
SurfaceMap DepthToSurface(const DepthImage& depth, const Intrinsics& k);

/// Recomputes normals of `map` from its vertices (central differences); `eye` is the camera
/// centre in the map's frame, used to orient the normals towards it.
void ComputeNormals(SurfaceMap& map, const Eigen::Vector3f& eye);

/// Halves a surface map by averaging the valid vertices and normals of each 2x2 block.
SurfaceMap DownsampleSurface(const SurfaceMap& map);

}  // namespace utto::recon

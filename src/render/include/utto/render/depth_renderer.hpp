#pragma once
// Ideal depth rendering of a triangle mesh with Embree: per pixel the z-depth in the camera frame,
// the cosine of the incidence angle and the hit triangle's label and instance.

#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <vector>

#include "utto/core/types.hpp"
#include "utto/render/camera.hpp"

namespace utto::render {

/// One rendered frame, row-major (index v * width + u). Pixels without a hit have depth 0,
/// label 0 and instance 0.
struct DepthFrame {
    int width = 0;
    int height = 0;
    std::vector<float> depth;  ///< metres, z in the camera frame
    std::vector<float>
        cos_incidence;              ///< |cos| of the angle between the ray and the surface normal
    std::vector<int32_t> label;     ///< the mesh's face scalar "label" (0 when absent)
    std::vector<int32_t> instance;  ///< the mesh's face scalar "instance" (0 when absent)
};

class DepthRenderer {
  public:
    /// Builds the Embree scene of `mesh` (triangles required). Throws Error on an empty mesh.
    explicit DepthRenderer(const core::Scene& mesh);
    ~DepthRenderer();
    DepthRenderer(const DepthRenderer&) = delete;
    DepthRenderer& operator=(const DepthRenderer&) = delete;

    /// Renders from the camera-to-world pose (OpenCV axes); hits beyond `max_depth` (m) are misses.
    [[nodiscard]] DepthFrame Render(const Eigen::Isometry3d& camera_to_world,
                                    const PinholeIntrinsics& intrinsics,
                                    double max_depth = 20.0) const;
    /// Distance along a unit ray to the first hit, or a negative value on a miss.
    [[nodiscard]] double CastRay(const Eigen::Vector3d& origin,
                                 const Eigen::Vector3d& direction) const;

  private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace utto::render

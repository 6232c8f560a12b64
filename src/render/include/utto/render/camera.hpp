#pragma once
// Pinhole depth-camera intrinsics. Defaults are ScanNet's depth camera (640x480, f = 577.6 px,
// principal point at the image centre); poses are camera-to-world, OpenCV axes (x right,
// y down, z forward).

#include <Eigen/Core>

namespace utto::render {

struct PinholeIntrinsics {
    int width = 640;
    int height = 480;
    double fx = 577.6;
    double fy = 577.6;
    double cx = 319.5;
    double cy = 239.5;
    /// Throws ConfigError when a size or focal length is not positive.
    void Validate() const;
    /// The same camera at another resolution (focal lengths and principal point scaled).
    [[nodiscard]] PinholeIntrinsics Resized(int new_width, int new_height) const;
    /// The 3x3 calibration matrix.
    [[nodiscard]] Eigen::Matrix3d K() const;
};

}  // namespace utto::render

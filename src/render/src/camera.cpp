#include "utto/render/camera.hpp"

#include <string>

#include "utto/core/error.hpp"

namespace utto::render {

void PinholeIntrinsics::Validate() const {
    if (width < 8 || width > 8192)
        throw core::ConfigError("camera.width = " + std::to_string(width) +
                                ": must be in [8, 8192]");
    if (height < 8 || height > 8192)
        throw core::ConfigError("camera.height = " + std::to_string(height) +
                                ": must be in [8, 8192]");
    if (!(fx > 0.0)) throw core::ConfigError("camera.fx = " + std::to_string(fx) + ": must be > 0");
    if (!(fy > 0.0)) throw core::ConfigError("camera.fy = " + std::to_string(fy) + ": must be > 0");
}

PinholeIntrinsics PinholeIntrinsics::Resized(int new_width, int new_height) const {
    PinholeIntrinsics k = *this;
    const double sx = static_cast<double>(new_width) / width,
                 sy = static_cast<double>(new_height) / height;
    k.width = new_width;
    k.height = new_height;
    k.fx = fx * sx;
    k.fy = fy * sy;
    k.cx = (cx + 0.5) * sx - 0.5;
    k.cy = (cy + 0.5) * sy - 0.5;
    return k;
}

Eigen::Matrix3d PinholeIntrinsics::K() const {
    Eigen::Matrix3d k;
    k << fx, 0.0, cx, 0.0, fy, cy, 0.0, 0.0, 1.0;
    return k;
}

}  // namespace utto::render

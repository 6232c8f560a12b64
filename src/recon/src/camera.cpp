#include "utto/recon/camera.hpp"

#include <cmath>

#include "utto/core/error.hpp"

namespace utto::recon {

void Intrinsics::Validate(const std::string& what) const {
    if (!(fx > 0) || !(fy > 0)) throw core::ConfigError(what + ".fx/fy: must be > 0");
    if (width <= 0 || height <= 0) throw core::ConfigError(what + ".width/height: must be > 0");
    if (!std::isfinite(cx) || !std::isfinite(cy))
        throw core::ConfigError(what + ".cx/cy: must be finite");
}

Intrinsics Intrinsics::Downsampled(int level) const {
    Intrinsics k = *this;
    for (int l = 0; l < level; ++l) {
        k.fx *= 0.5;
        k.fy *= 0.5;
        k.cx = (k.cx + 0.5) * 0.5 - 0.5;
        k.cy = (k.cy + 0.5) * 0.5 - 0.5;
        k.width /= 2;
        k.height /= 2;
    }
    return k;
}

DepthImage DepthFromRaw(const std::vector<uint16_t>& raw, int width, int height, double scale,
                        uint16_t invalid_value, double max_depth) {
    DepthImage img;
    img.width = width;
    img.height = height;
    img.depth.resize(raw.size());
    const float inv = static_cast<float>(1.0 / scale);
    const float dmax = static_cast<float>(max_depth);
    for (size_t i = 0; i < raw.size(); ++i) {
        const uint16_t v = raw[i];
        float d = (v == 0 || v == invalid_value) ? 0.0f : static_cast<float>(v) * inv;
        if (d > dmax) d = 0.0f;
        img.depth[i] = d;
    }
    return img;
}

}  // namespace utto::recon

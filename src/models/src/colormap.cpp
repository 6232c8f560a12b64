#include "utto/models/colormap.hpp"

#include <algorithm>
#include <cmath>

#include "utto/core/error.hpp"

namespace utto::models {

Eigen::Vector3f Turbo(float x) {
    // Coefficients of the polynomial fit, constant term first (published constants).
    static constexpr double kR[6] = {0.13572138,   4.61539260,    -42.66032258,
                                     132.13108234, -152.94239396, 59.28637943};
    static constexpr double kG[6] = {0.09140261,   2.19418839, 4.84296658,
                                     -14.18503333, 4.27729857, 2.82956604};
    static constexpr double kB[6] = {0.10667330,   12.64194608,  -60.58204836,
                                     110.36276771, -89.90310912, 27.34824973};
    const double t = std::isfinite(x) ? std::clamp(static_cast<double>(x), 0.0, 1.0) : 0.0;
    auto poly = [t](const double* c) {
        double v = c[5];
        for (int k = 4; k >= 0; --k) v = v * t + c[k];
        return static_cast<float>(std::clamp(v, 0.0, 1.0));
    };
    return {poly(kR), poly(kG), poly(kB)};
}

Eigen::Matrix<uint8_t, 3, 1> TurboRgb8(float x) {
    const Eigen::Vector3f c = Turbo(x);
    Eigen::Matrix<uint8_t, 3, 1> out;
    for (int k = 0; k < 3; ++k) out[k] = static_cast<uint8_t>(std::lround(c[k] * 255.0f));
    return out;
}

RgbImage ColorizeDepth(const float* depth, int height, int width, float near_m, float far_m) {
    if (!(far_m > near_m)) {
        throw core::ConfigError("depth colormap range: far = " + std::to_string(far_m) +
                                " must be > near = " + std::to_string(near_m));
    }
    RgbImage img;
    img.height = height;
    img.width = width;
    img.rgb.assign(static_cast<size_t>(height) * static_cast<size_t>(width) * 3, 0.0f);
    const float inv = 1.0f / (far_m - near_m);
    for (int r = 0; r < height; ++r) {
        for (int c = 0; c < width; ++c) {
            const float d =
                depth[static_cast<size_t>(r) * static_cast<size_t>(width) + static_cast<size_t>(c)];
            if (!(d > 0.0f) || !std::isfinite(d)) continue;
            const Eigen::Vector3f rgb = Turbo((d - near_m) * inv);
            std::copy(rgb.data(), rgb.data() + 3, img.Pixel(r, c));
        }
    }
    return img;
}

}  // namespace utto::models

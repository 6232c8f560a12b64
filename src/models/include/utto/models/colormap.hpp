#pragma once
// The fixed colormap used to colourise depth renderings and uncertainty: Google's Turbo (Mikhail,
// 2019), evaluated with the published degree-5 polynomial fit of its RGB curves (Ruofei Du's
// approximation, close to but not identical with the 256-entry Turbo table).

#include <Eigen/Core>
#include <cstdint>

#include "utto/models/image_encoder.hpp"

namespace utto::models {

/// Turbo colour of x in [0, 1] (clamped), RGB in [0, 1].
Eigen::Vector3f Turbo(float x);

/// Turbo colour as 8-bit RGB.
Eigen::Matrix<uint8_t, 3, 1> TurboRgb8(float x);

/// Colourises an H x W depth image (row-major, metres): depth d maps to Turbo((d - near) /
/// (far - near)); pixels with no depth (<= 0 or non-finite) are black. Requires far > near.
RgbImage ColorizeDepth(const float* depth, int height, int width, float near_m, float far_m);

}  // namespace utto::models

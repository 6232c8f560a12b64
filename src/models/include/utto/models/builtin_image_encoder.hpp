#pragma once
// The built-in image encoder ("builtin"): a fixed, hand-designed dense descriptor of a colourised
// depth rendering. No learning and no data. Per patch of `patch` x `patch` pixels it computes, at
// two scales (the patch itself and the 2x larger window centred on it, clipped to the image):
//   - the mean colour per channel (3 dims),
//   - local contrast: the standard deviation of the colour around that mean (1 dim),
//   - Sobel colour gradients (per pixel the channel with the largest magnitude, as in HOG): a
//     magnitude-weighted histogram of the signed orientation in 8 bins of 45 degrees, divided by
//     the window's pixel count (8 dims), and their mean magnitude (1 dim);
// 13 dims per scale, e = 26, the whole vector L2-normalised (an all-zero window stays zero).
// Pixels outside the image are clamped to the border for the Sobel filter. Everything is a mean
// over a window, so a constant region gives the same descriptor wherever it lies.

#include <string>

#include "utto/models/image_encoder.hpp"

namespace utto::models {

struct BuiltinImageEncoderConfig {
    int patch = 16;  ///< patch side in pixels; the grid is ceil-free: H / patch x W / patch
    /// Throws ConfigError when patch < 2.
    void Validate() const;
};

/// Descriptor dimension of the built-in image encoder (26).
inline constexpr int kBuiltinImageFeatureDim = 26;

class BuiltinImageEncoder : public ImageEncoder {
  public:
    explicit BuiltinImageEncoder(const BuiltinImageEncoderConfig& config = {});
    /// Dense descriptors on a (H / patch) x (W / patch) grid (at least 1 x 1).
    [[nodiscard]] PatchFeatures Encode(const RgbImage& image) const override;
    [[nodiscard]] std::string Describe() const override;

  private:
    BuiltinImageEncoderConfig config_;
};

}  // namespace utto::models

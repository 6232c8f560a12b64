#pragma once
// Frozen image encoders for colourised depth renderings (docs/method.md §2.3): an H x W RGB image
// in, a grid of dense patch features out. Specs for MakeImageEncoder:
//   torchscript:MODEL.pt   a DINO/DINOv2-style module, contract in torch_models.hpp
//   builtin                the built-in dense descriptor (builtin_image_encoder.hpp)

#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include "utto/core/types.hpp"

namespace utto::models {

/// An RGB float image, row-major H x W x 3, channel values in [0, 1] (not mean/std normalised).
struct RgbImage {
    int height = 0;
    int width = 0;
    std::vector<float> rgb;  ///< size height * width * 3
    [[nodiscard]] float* Pixel(int row, int col) {
        return rgb.data() + (static_cast<size_t>(row) * width + col) * 3;
    }
    [[nodiscard]] const float* Pixel(int row, int col) const {
        return rgb.data() + (static_cast<size_t>(row) * width + col) * 3;
    }
};

/// Dense features on a grid_h x grid_w patch grid covering the whole image: patch (i, j) covers
/// pixel rows [i * H / grid_h, (i + 1) * H / grid_h) and the matching columns.
struct PatchFeatures {
    int grid_h = 0;
    int grid_w = 0;
    int image_h = 0;
    int image_w = 0;
    core::MatrixXfR features;  ///< (grid_h * grid_w) x e, row i * grid_w + j
    /// Row of `features` holding the patch that covers pixel (row, col).
    [[nodiscard]] int64_t PatchOf(int row, int col) const {
        const int i = static_cast<int>(static_cast<int64_t>(row) * grid_h / image_h);
        const int j = static_cast<int>(static_cast<int64_t>(col) * grid_w / image_w);
        return static_cast<int64_t>(i) * grid_w + j;
    }
    /// The dense feature at image position (y, x) in pixels (continuous, pixel centres at +0.5):
    /// bilinear between the centres of the four nearest patches, clamped at the borders (the
    /// feature map upsampled to the image, as dense 2D features are read).
    void Sample(double y, double x, Eigen::Ref<Eigen::RowVectorXf> out) const {
        const double gy = std::clamp(y * grid_h / image_h - 0.5, 0.0, double(grid_h - 1));
        const double gx = std::clamp(x * grid_w / image_w - 0.5, 0.0, double(grid_w - 1));
        const int i0 = static_cast<int>(gy), j0 = static_cast<int>(gx);
        const int i1 = std::min(i0 + 1, grid_h - 1), j1 = std::min(j0 + 1, grid_w - 1);
        const auto fy = static_cast<float>(gy - i0), fx = static_cast<float>(gx - j0);
        out = (1.0f - fy) * ((1.0f - fx) * features.row(int64_t(i0) * grid_w + j0) +
                             fx * features.row(int64_t(i0) * grid_w + j1)) +
              fy * ((1.0f - fx) * features.row(int64_t(i1) * grid_w + j0) +
                    fx * features.row(int64_t(i1) * grid_w + j1));
    }
};

class ImageEncoder {
  public:
    virtual ~ImageEncoder() = default;
    /// Dense patch features of one image; throws Error naming the model on bad output.
    [[nodiscard]] virtual PatchFeatures Encode(const RgbImage& image) const = 0;
    /// A short description for run records.
    [[nodiscard]] virtual std::string Describe() const = 0;
};

struct ImageEncoderOptions {
    int threads = 0;  ///< torchscript: intra-op threads; 0 = all cores
};

/// Builds an image encoder from a spec; throws ConfigError on a bad spec.
std::unique_ptr<ImageEncoder> MakeImageEncoder(const std::string& spec,
                                               const ImageEncoderOptions& options = {});

/// ImageNet channel statistics used to normalise images for DINO/DINOv2 (and CLIP-style) models.
inline constexpr float kImageNetMean[3] = {0.485f, 0.456f, 0.406f};
inline constexpr float kImageNetStd[3] = {0.229f, 0.224f, 0.225f};

}  // namespace utto::models

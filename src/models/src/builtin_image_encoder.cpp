#include "utto/models/builtin_image_encoder.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "utto/core/error.hpp"

namespace utto::models {
namespace {

constexpr int kBins = 8;
constexpr int kPerScale = 13;

/// Per-pixel prefix sums (summed-area tables) of the quantities the descriptor averages.
struct Integrals {
    static constexpr int kChannels = 3 + 3 + kBins + 1;  // rgb, rgb^2, orientation bins, magnitude
    int h = 0;
    int w = 0;
    std::vector<double> sum;  ///< (h + 1) x (w + 1) x kChannels
    [[nodiscard]] double* At(int r, int c) {
        return sum.data() + (static_cast<size_t>(r) * (w + 1) + c) * kChannels;
    }
    [[nodiscard]] const double* At(int r, int c) const {
        return sum.data() + (static_cast<size_t>(r) * (w + 1) + c) * kChannels;
    }
    /// Sum of channel k over rows [r0, r1) and columns [c0, c1).
    [[nodiscard]] double Box(int r0, int r1, int c0, int c1, int k) const {
        return At(r1, c1)[k] - At(r0, c1)[k] - At(r1, c0)[k] + At(r0, c0)[k];
    }
};

Integrals BuildIntegrals(const RgbImage& image) {
    const int h = image.height;
    const int w = image.width;
    Integrals in;
    in.h = h;
    in.w = w;
    in.sum.assign(static_cast<size_t>(h + 1) * (w + 1) * Integrals::kChannels, 0.0);
    // Per-pixel values first (parallel over rows), prefix sums after (serial, deterministic).
    tbb::parallel_for(tbb::blocked_range<int>(0, h), [&](const tbb::blocked_range<int>& rows) {
        auto px = [&](int r, int c, int ch) {
            r = std::clamp(r, 0, h - 1);
            c = std::clamp(c, 0, w - 1);
            return image.Pixel(r, c)[ch];
        };
        for (int r = rows.begin(); r < rows.end(); ++r) {
            for (int c = 0; c < w; ++c) {
                double* v = in.At(r + 1, c + 1);
                const float* p = image.Pixel(r, c);
                double best_mag = 0.0;
                double best_gx = 0.0;
                double best_gy = 0.0;
                for (int ch = 0; ch < 3; ++ch) {
                    v[ch] = p[ch];
                    v[3 + ch] = static_cast<double>(p[ch]) * p[ch];
                    const double gx =
                        (px(r - 1, c + 1, ch) + 2.0 * px(r, c + 1, ch) + px(r + 1, c + 1, ch)) -
                        (px(r - 1, c - 1, ch) + 2.0 * px(r, c - 1, ch) + px(r + 1, c - 1, ch));
                    const double gy =
                        (px(r + 1, c - 1, ch) + 2.0 * px(r + 1, c, ch) + px(r + 1, c + 1, ch)) -
                        (px(r - 1, c - 1, ch) + 2.0 * px(r - 1, c, ch) + px(r - 1, c + 1, ch));
                    const double mag = std::sqrt(gx * gx + gy * gy);
                    if (mag > best_mag) {
                        best_mag = mag;
                        best_gx = gx;
                        best_gy = gy;
                    }
                }
                if (best_mag > 0.0) {
                    const double angle = std::atan2(best_gy, best_gx) + std::numbers::pi;
                    int bin = static_cast<int>(angle / (2.0 * std::numbers::pi) * kBins);
                    bin = std::clamp(bin, 0, kBins - 1);
                    v[6 + bin] = best_mag;
                }
                v[6 + kBins] = best_mag;
            }
        }
    });
    for (int r = 1; r <= h; ++r) {
        for (int c = 1; c <= w; ++c) {
            double* v = in.At(r, c);
            const double* up = in.At(r - 1, c);
            const double* left = in.At(r, c - 1);
            const double* diag = in.At(r - 1, c - 1);
            for (int k = 0; k < Integrals::kChannels; ++k) v[k] += up[k] + left[k] - diag[k];
        }
    }
    return in;
}

/// The 13 descriptor dims of the window rows [r0, r1), columns [c0, c1).
void WindowDescriptor(const Integrals& in, int r0, int r1, int c0, int c1, float* out) {
    const double n = static_cast<double>(r1 - r0) * (c1 - c0);
    double var = 0.0;
    for (int ch = 0; ch < 3; ++ch) {
        const double mean = in.Box(r0, r1, c0, c1, ch) / n;
        out[ch] = static_cast<float>(mean);
        var += std::max(0.0, in.Box(r0, r1, c0, c1, 3 + ch) / n - mean * mean);
    }
    out[3] = static_cast<float>(std::sqrt(var / 3.0));
    for (int b = 0; b < kBins; ++b)
        out[4 + b] = static_cast<float>(in.Box(r0, r1, c0, c1, 6 + b) / n);
    out[4 + kBins] = static_cast<float>(in.Box(r0, r1, c0, c1, 6 + kBins) / n);
}

}  // namespace

void BuiltinImageEncoderConfig::Validate() const {
    if (patch < 2)
        throw core::ConfigError("builtin image encoder: patch = " + std::to_string(patch) +
                                ": must be >= 2");
}

BuiltinImageEncoder::BuiltinImageEncoder(const BuiltinImageEncoderConfig& config)
    : config_(config) {
    config_.Validate();
}

std::string BuiltinImageEncoder::Describe() const {
    return "builtin (turbo-depth descriptor: mean colour, contrast, Sobel orientation histogram; " +
           std::to_string(config_.patch) +
           " px patches, 2 scales, e = " + std::to_string(kBuiltinImageFeatureDim) + ")";
}

PatchFeatures BuiltinImageEncoder::Encode(const RgbImage& image) const {
    if (image.height <= 0 || image.width <= 0 ||
        image.rgb.size() != static_cast<size_t>(image.height) * image.width * 3) {
        throw core::Error(
            "builtin image encoder: the image is empty or its buffer has the wrong size");
    }
    const Integrals in = BuildIntegrals(image);
    PatchFeatures out;
    out.image_h = image.height;
    out.image_w = image.width;
    out.grid_h = std::max(1, image.height / config_.patch);
    out.grid_w = std::max(1, image.width / config_.patch);
    out.features.setZero(static_cast<int64_t>(out.grid_h) * out.grid_w, kBuiltinImageFeatureDim);
    tbb::parallel_for(
        tbb::blocked_range<int>(0, out.grid_h), [&](const tbb::blocked_range<int>& rows) {
            for (int i = rows.begin(); i < rows.end(); ++i) {
                // The patch's pixel range, exactly as PatchFeatures::PatchOf assigns pixels.
                const int r0 = static_cast<int>(
                    (static_cast<int64_t>(i) * image.height + out.grid_h - 1) / out.grid_h);
                const int r1 = static_cast<int>(
                    (static_cast<int64_t>(i + 1) * image.height + out.grid_h - 1) / out.grid_h);
                for (int j = 0; j < out.grid_w; ++j) {
                    const int c0 = static_cast<int>(
                        (static_cast<int64_t>(j) * image.width + out.grid_w - 1) / out.grid_w);
                    const int c1 = static_cast<int>(
                        (static_cast<int64_t>(j + 1) * image.width + out.grid_w - 1) / out.grid_w);
                    float* f = out.features.row(static_cast<int64_t>(i) * out.grid_w + j).data();
                    WindowDescriptor(in, r0, r1, c0, c1, f);
                    const int hr = (r1 - r0 + 1) / 2;
                    const int hc = (c1 - c0 + 1) / 2;
                    WindowDescriptor(in, std::max(0, r0 - hr), std::min(image.height, r1 + hr),
                                     std::max(0, c0 - hc), std::min(image.width, c1 + hc),
                                     f + kPerScale);
                    Eigen::Map<Eigen::VectorXf> v(f, kBuiltinImageFeatureDim);
                    const float norm = v.norm();
                    if (norm > 0.0f) v /= norm;
                }
            }
        });
    return out;
}

}  // namespace utto::models

#pragma once
// Pinhole intrinsics and depth images in metres (OpenCV camera convention, depth = z).

#include <cstdint>
#include <string>
#include <vector>

namespace utto::recon {

/// Pinhole intrinsics of the depth camera; width and height in pixels.
struct Intrinsics {
    double fx = 0, fy = 0, cx = 0, cy = 0;
    int width = 0, height = 0;

    /// Throws ConfigError naming `what` when a focal length or the size is not positive.
    void Validate(const std::string& what = "intrinsics") const;
    /// The intrinsics of the image downsampled by 2^level (pixel centres kept consistent).
    [[nodiscard]] Intrinsics Downsampled(int level) const;
};

/// A depth image in metres, row-major; 0 marks an invalid pixel.
struct DepthImage {
    int width = 0, height = 0;
    std::vector<float> depth;

    [[nodiscard]] float At(int x, int y) const { return depth[static_cast<size_t>(y) * width + x]; }
};

/// Converts raw 16-bit depth to metres: value / scale; 0 and `invalid_value` become 0, and depths
/// outside (0, max_depth] become 0.
DepthImage DepthFromRaw(const std::vector<uint16_t>& raw, int width, int height, double scale,
                        uint16_t invalid_value = 0, double max_depth = 1e9);

}  // namespace utto::recon

#pragma once
// 16-bit single-channel PNG images (depth maps), through libpng.

#include <cstdint>
#include <string>
#include <vector>

namespace utto::recon::io {

/// A 16-bit grayscale image, row-major.
struct Image16 {
    int width = 0, height = 0;
    std::vector<uint16_t> pixels;
};

/// Reads a 16-bit grayscale PNG; throws FileError when the file is missing, is not a PNG, or is
/// not single-channel 16-bit (a depth map stored at 8 bits or as colour is rejected).
Image16 ReadPng16(const std::string& path);

/// Writes a 16-bit grayscale PNG atomically.
void WritePng16(const std::string& path, const Image16& image);

}  // namespace utto::recon::io

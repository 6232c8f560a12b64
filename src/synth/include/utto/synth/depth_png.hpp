#pragma once
// 16-bit greyscale PNG depth images (ScanNet / TUM style: uint16, 0 = invalid), written with
// fixed compression settings so that the same image always gives the same bytes.

#include <cstdint>
#include <string>
#include <vector>

namespace utto::synth {

struct DepthImage16 {
    int width = 0;
    int height = 0;
    std::vector<uint16_t> pixels;  ///< row-major
};

/// Metres to uint16 at `units_per_metre` (1000: millimetres), rounded; 0 and out-of-range are 0.
DepthImage16 QuantiseDepth(const std::vector<float>& depth_m, int width, int height,
                           double units_per_metre = 1000.0);

/// Writes a 16-bit greyscale PNG atomically. Throws FileError on failure.
void WriteDepthPng(const std::string& path, const DepthImage16& image);

/// Reads a 16-bit (or 8-bit) greyscale PNG. Throws FileError naming the file on a bad image.
DepthImage16 ReadDepthPng(const std::string& path);

}  // namespace utto::synth

#pragma once
// Top-down orthographic renders of per-vertex colours (labels, uncertainty): triangles are
// rasterised with a z-buffer (the highest surface wins), point clouds are splatted. Geometry above
// a cut plane (like a floor plan's) is left out so the ceiling does not hide the room. Scene colour
// never enters: the colours are the caller's (palette or colormap).

#include <cstdint>
#include <string>
#include <vector>

#include "utto/core/types.hpp"

namespace utto::render {

struct Rgb8Image {
    int width = 0, height = 0;
    std::vector<uint8_t> rgb;  ///< row-major, 3 bytes per pixel
};

/// Renders the scene from above (+Z down the view), the longer x-y side `size` pixels wide;
/// background white. `colors` is V x 3. Faces and points reaching above z_min + cut_fraction *
/// (z_max - z_min) are not drawn (cut_fraction >= 1 draws everything).
Rgb8Image RenderTopView(const core::Points3f& positions, const core::Faces3i& faces,
                        const core::Colors3u& colors, int size = 800, double cut_fraction = 0.85);

/// Writes an 8-bit RGB PNG (libpng). Throws FileError on failure.
void WriteRgbPng(const std::string& path, const Rgb8Image& image);

/// Reads an 8-bit RGB PNG (for tests and tools). Throws FileError on a bad file.
Rgb8Image ReadRgbPng(const std::string& path);

}  // namespace utto::render

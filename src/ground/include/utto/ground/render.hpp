#pragma once
// The top-down picture of a grounding: the navigation grid (free white, traversable but too
// close to an obstacle light grey, occupied dark grey, unknown mid grey), every class component
// in its class colour, each goal as an arrow along its yaw with its number, the start as a ring.

#include <array>
#include <cstdint>
#include <vector>

#include "utto/ground/grounder.hpp"

namespace utto::ground {

struct RgbImage {
    int width = 0, height = 0;
    std::vector<uint8_t> rgb;  ///< row-major, 3 bytes per pixel, row 0 at the largest y
};

/// One class to draw: its grounding, colour and the number of its first candidate.
struct DrawnClass {
    const ClassGrounding* grounding = nullptr;
    std::array<uint8_t, 3> color{};
    int first_number = 1;  ///< candidate k (0-based rank) is numbered first_number + k
};

/// Renders the picture, about `size` pixels along the longer side (whole pixels per cell).
RgbImage RenderGoalsTop(const NavigationGrid& grid, const StartCell& start,
                        const std::vector<DrawnClass>& classes, int size = 800);

}  // namespace utto::ground

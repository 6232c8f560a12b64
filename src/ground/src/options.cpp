#include "utto/ground/options.hpp"

#include <charconv>
#include <cmath>
#include <string>

#include "utto/core/error.hpp"

namespace utto::ground {
namespace {

std::string Num(double v) {
    char buf[32];
    std::snprintf(buf, sizeof(buf), "%g", v);
    return buf;
}

void Require(bool ok, const char* field, double value, const std::string& bound) {
    if (!ok)
        throw core::ConfigError(std::string("ground.") + field + " = " + Num(value) + ": " + bound);
}

bool ParseNumber(std::string_view s, double* v) {
    while (!s.empty() && s.front() == ' ') s.remove_prefix(1);
    while (!s.empty() && s.back() == ' ') s.remove_suffix(1);
    const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), *v);
    return ec == std::errc() && p == s.data() + s.size() && !s.empty() && std::isfinite(*v);
}

}  // namespace

void GroundOptions::Validate() const {
    Require(cell > 0 && std::isfinite(cell), "cell", cell, "must be > 0");
    Require(robot_radius >= 0 && std::isfinite(robot_radius), "robot_radius", robot_radius,
            "must be >= 0");
    Require(floor_clearance >= 0, "floor_clearance", floor_clearance, "must be >= 0");
    Require(robot_height > floor_clearance && std::isfinite(robot_height), "robot_height",
            robot_height, "must be > floor_clearance (" + Num(floor_clearance) + ")");
    Require(floor_tolerance > 0 && floor_tolerance <= floor_clearance, "floor_tolerance",
            floor_tolerance, "must be > 0 and <= floor_clearance (" + Num(floor_clearance) + ")");
    Require(floor_bin > 0, "floor_bin", floor_bin, "must be > 0");
    Require(floor_share > 0 && floor_share <= 1, "floor_share", floor_share, "must be in (0, 1]");
    Require(standoff_min >= 0 && std::isfinite(standoff_min), "standoff_min", standoff_min,
            "must be >= 0");
    Require(standoff_max > standoff_min && std::isfinite(standoff_max), "standoff_max",
            standoff_max, "must be > standoff_min (" + Num(standoff_min) + ")");
    Require(std::isfinite(min_confidence), "min_confidence", min_confidence, "must be finite");
    Require(min_component_area >= 0 && std::isfinite(min_component_area), "min_component_area",
            min_component_area, "must be >= 0");
    Require(open_cells >= 0 && open_cells <= 10, "open_cells", open_cells, "must be in 0..10");
    Require(close_cells >= 0 && close_cells <= 10, "close_cells", close_cells, "must be in 0..10");
    Require(start_snap >= 0 && std::isfinite(start_snap), "start_snap", start_snap, "must be >= 0");
}

void GroundOptions::ParseStandoff(const std::string& text) {
    const size_t colon = text.find(':');
    double lo = 0, hi = 0;
    if (colon == std::string::npos || !ParseNumber(std::string_view(text).substr(0, colon), &lo) ||
        !ParseNumber(std::string_view(text).substr(colon + 1), &hi)) {
        throw core::ConfigError("--standoff = '" + text +
                                "': expected MIN:MAX in metres, e.g. 0.3:1.0");
    }
    if (!(lo >= 0) || !(hi > lo)) {
        throw core::ConfigError("--standoff = '" + text + "': expected 0 <= MIN < MAX");
    }
    standoff_min = lo;
    standoff_max = hi;
}

}  // namespace utto::ground

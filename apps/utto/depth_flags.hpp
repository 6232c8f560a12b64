#pragma once
// Flags shared by the commands that read a depth sequence (`reconstruct`, `fuse2d`).

#include <array>
#include <sstream>
#include <string>

#include "utto/core/error.hpp"

namespace utto::app {

/// Parses --intrinsics "fx,fy,cx,cy"; throws ConfigError naming the flag otherwise.
inline std::array<double, 4> ParseIntrinsics(const std::string& text) {
    std::array<double, 4> v{};
    std::stringstream ss(text);
    std::string item;
    size_t n = 0;
    while (std::getline(ss, item, ',')) {
        if (n >= 4) break;
        try {
            v[n++] = std::stod(item);
        } catch (const std::exception&) {
            throw core::ConfigError("--intrinsics = " + text + ": expected fx,fy,cx,cy");
        }
    }
    if (n != 4)
        throw core::ConfigError("--intrinsics = " + text + ": expected four numbers fx,fy,cx,cy");
    return v;
}

}  // namespace utto::app

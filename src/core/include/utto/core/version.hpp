#pragma once

namespace utto::core {
/// Software version recorded in every run record.
inline constexpr const char* kVersion = "0.1.0";
}  // namespace utto::core

#pragma once
// The shared real-data folder: $UTTO_DATA_DIR, else ../shared/data beside the repository.
#include <cstdlib>
#include <string>

namespace utto::testing {
inline std::string DataDir() {
    if (const char* env = std::getenv("UTTO_DATA_DIR")) return env;
    return std::string(UTTO_SOURCE_DIR) + "/../shared/data";
}
}  // namespace utto::testing

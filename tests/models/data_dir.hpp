#pragma once
// Locates ../shared/data (or $UTTO_DATA_DIR) for tests that read the real data in place.

#include <cstdlib>
#include <string>

namespace utto::testing {

inline std::string DataDir() {
    if (const char* env = std::getenv("UTTO_DATA_DIR"); env != nullptr && *env != '\0') return env;
    return std::string(UTTO_SOURCE_DIR) + "/../shared/data";
}

}  // namespace utto::testing

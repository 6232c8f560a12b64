#pragma once
// Where the real test data lives: $UTTO_DATA_DIR, else ../shared/data beside the source tree.

#include <cstdlib>
#include <string>

namespace utto::testing {

inline std::string DataDir() {
    if (const char* env = std::getenv("UTTO_DATA_DIR"); env && *env) return env;
    return std::string(UTTO_SOURCE_DIR) + "/../shared/data";
}

}  // namespace utto::testing

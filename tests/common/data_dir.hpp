#pragma once
// Where the real test data lives ($UTTO_DATA_DIR, else ../shared/data beside the source tree), and
// what a test does when it is absent: a user's clean clone has no ../shared, so such tests skip
// with a message naming the variable to set; CI sets UTTO_REQUIRE_DATA=1, where a missing folder
// is a failure instead.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace utto::testing {

/// The real-data folder: $UTTO_DATA_DIR when set and non-empty, else ../shared/data.
inline std::string DataDir() {
    if (const char* env = std::getenv("UTTO_DATA_DIR"); env != nullptr && *env != '\0') return env;
    return std::string(UTTO_SOURCE_DIR) + "/../shared/data";
}

/// True when UTTO_REQUIRE_DATA=1: absent real data fails the tests that need it.
inline bool DataRequired() {
    const char* env = std::getenv("UTTO_REQUIRE_DATA");
    return env != nullptr && std::string(env) == "1";
}

/// The message for a missing real-data path.
inline std::string MissingDataMessage(const std::string& path) {
    return "real data not found: " + path +
           " (set UTTO_DATA_DIR to the folder holding tum_fr1_xyz/, labels/, clip/, ...)";
}

}  // namespace utto::testing

/// Use at the top of a test body (or a fixture's SetUp) that reads `relative` under DataDir():
/// when it is absent the test is skipped with a message naming UTTO_DATA_DIR (the data is not
/// part of the repository), or fails when UTTO_REQUIRE_DATA=1.
#define UTTO_REQUIRE_DATA(relative)                                                        \
    do {                                                                                   \
        const std::string utto_data_path_ = ::utto::testing::DataDir() + "/" + (relative); \
        if (!std::filesystem::exists(utto_data_path_)) {                                   \
            if (::utto::testing::DataRequired())                                           \
                FAIL() << ::utto::testing::MissingDataMessage(utto_data_path_);            \
            GTEST_SKIP() << ::utto::testing::MissingDataMessage(utto_data_path_);          \
        }                                                                                  \
    } while (0)

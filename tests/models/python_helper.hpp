#pragma once
// Runs a Python snippet with Debian's /usr/bin/python3 (which has torch and numpy) to make tiny
// real models and programs during a test.

#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "../common/temp_dir.hpp"

namespace utto::testing {

inline constexpr const char* kPython = "/usr/bin/python3";

/// Writes `code` to dir/name and runs it with `args`; returns the exit status.
inline int RunPython(const TempDir& dir, const std::string& name, const std::string& code,
                     const std::string& args = "") {
    const std::string script = dir.File(name);
    WriteBytes(script, code);
    const std::string cmd = std::string(kPython) + " " + script + " " + args + " > " +
                            dir.File(name + ".log") + " 2>&1";
    const int rc = std::system(cmd.c_str());
    if (rc != 0) ADD_FAILURE() << cmd << " failed:\n" << ReadBytes(dir.File(name + ".log"));
    return rc;
}

}  // namespace utto::testing

#pragma once
// Runs the built `utto` binary (UTTO_BINARY, defined by the test's CMake target) quietly and
// returns its exit status, -1 when it did not exit normally.

#include <sys/wait.h>

#include <cstdlib>
#include <string>

namespace utto::testing {

inline int RunUtto(const std::string& args) {
    const std::string cmd = std::string(UTTO_BINARY) + " --quiet " + args + " > /dev/null 2>&1";
    const int status = std::system(cmd.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace utto::testing

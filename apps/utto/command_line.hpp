#pragma once
// The command line of this process, for run records.

#include <fstream>
#include <string>

namespace utto::app {

/// The process's argv joined by spaces (read from /proc/self/cmdline).
inline std::string CommandLine() {
    std::ifstream in("/proc/self/cmdline", std::ios::binary);
    std::string s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    for (char& ch : s)
        if (ch == '\0') ch = ' ';
    while (!s.empty() && s.back() == ' ') s.pop_back();
    return s;
}

}  // namespace utto::app

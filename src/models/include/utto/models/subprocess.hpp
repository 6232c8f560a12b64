#pragma once
// Runs a shell command with a wall-clock limit, keeping the tail of what it printed.

#include <filesystem>
#include <string>

namespace utto::models {

struct CommandResult {
    int exit_code = -1;       ///< the exit status, or -1 when killed by a signal or the timeout
    int signal = 0;           ///< the terminating signal, 0 if it exited
    bool timed_out = false;   ///< killed (with its process group) after timeout_s
    std::string output_tail;  ///< the last `tail_bytes` of its stdout and stderr, merged
    double wall_s = 0.0;
    [[nodiscard]] bool Ok() const { return exit_code == 0 && !timed_out; }
    /// "exited with status 3", "was killed by signal 9", "timed out after 2 s".
    [[nodiscard]] std::string Describe(double timeout_s) const;
};

/// Runs `/bin/sh -c command` in its own process group; stdin is /dev/null. Throws Error when the
/// process cannot be started.
CommandResult RunShellCommand(const std::string& command, double timeout_s,
                              size_t tail_bytes = 4000);

/// A fresh private folder under the system temporary directory, removed on destruction (the files
/// an external program reads and writes).
class ScratchDir {
  public:
    ScratchDir();
    ~ScratchDir();
    ScratchDir(const ScratchDir&) = delete;
    ScratchDir& operator=(const ScratchDir&) = delete;
    [[nodiscard]] std::string File(const std::string& name) const {
        return (path_ / name).string();
    }

  private:
    std::filesystem::path path_;
};

/// Quotes `s` for /bin/sh unless it holds only characters that need no quoting.
std::string ShellQuote(const std::string& s);

}  // namespace utto::models

#include "utto/models/subprocess.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <thread>

#include "utto/core/error.hpp"
#include "utto/core/stopwatch.hpp"

namespace utto::models {

std::string CommandResult::Describe(double timeout_s) const {
    if (timed_out)
        return "timed out after " + std::to_string(static_cast<long long>(std::ceil(timeout_s))) +
               " s";
    if (signal != 0) return "was killed by signal " + std::to_string(signal);
    return "exited with status " + std::to_string(exit_code);
}

std::string ShellQuote(const std::string& s) {
    const bool safe = !s.empty() && s.find_first_not_of(
                                        "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz"
                                        "0123456789/._-+=:,@%") == std::string::npos;
    if (safe) return s;
    std::string q = "'";
    for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

CommandResult RunShellCommand(const std::string& command, double timeout_s, size_t tail_bytes) {
    std::array<int, 2> fds{};
    if (pipe2(fds.data(), O_CLOEXEC) != 0)
        throw core::Error("cannot create a pipe for '" + command + "': " + std::strerror(errno));
    const core::Stopwatch clock;
    const pid_t pid = fork();
    if (pid < 0) {
        close(fds[0]), close(fds[1]);
        throw core::Error("cannot start '" + command + "': fork failed: " + std::strerror(errno));
    }
    if (pid == 0) {  // child: only async-signal-safe calls until exec
        setpgid(0, 0);
        const int devnull = open("/dev/null", O_RDONLY);
        if (devnull >= 0) dup2(devnull, 0);
        dup2(fds[1], 1);
        dup2(fds[1], 2);
        execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
        _exit(127);
    }
    setpgid(pid, pid);
    close(fds[1]);
    CommandResult result;
    std::array<char, 4096> buffer{};
    bool open_pipe = true;
    int status = 0;
    bool reaped = false;
    while (true) {
        const double left = timeout_s - clock.Seconds();
        if (left <= 0.0) {
            result.timed_out = true;
            break;
        }
        if (open_pipe) {
            pollfd p{fds[0], POLLIN, 0};
            const int wait_ms = static_cast<int>(std::min(left * 1000.0 + 1.0, 200.0));
            if (poll(&p, 1, wait_ms) > 0) {
                const ssize_t n = read(fds[0], buffer.data(), buffer.size());
                if (n > 0) {
                    result.output_tail.append(buffer.data(), static_cast<size_t>(n));
                    if (result.output_tail.size() > 2 * tail_bytes)
                        result.output_tail.erase(0, result.output_tail.size() - tail_bytes);
                } else if (n == 0 || errno != EINTR) {
                    open_pipe = false;
                }
            }
        } else {
            std::this_thread::sleep_for(std::chrono::milliseconds(5));
        }
        const pid_t w = waitpid(pid, &status, WNOHANG);
        if (w == pid) {
            reaped = true;
            if (!open_pipe) break;
            // drain what is left without blocking past the limit
            pollfd p{fds[0], POLLIN, 0};
            while (poll(&p, 1, 0) > 0) {
                const ssize_t n = read(fds[0], buffer.data(), buffer.size());
                if (n <= 0) break;
                result.output_tail.append(buffer.data(), static_cast<size_t>(n));
            }
            break;
        }
    }
    if (!reaped) {  // timed out: the whole process group goes
        kill(-pid, SIGKILL);
        waitpid(pid, &status, 0);
    }
    close(fds[0]);
    if (result.output_tail.size() > tail_bytes)
        result.output_tail.erase(0, result.output_tail.size() - tail_bytes);
    result.wall_s = clock.Seconds();
    if (!result.timed_out) {
        if (WIFEXITED(status)) result.exit_code = WEXITSTATUS(status);
        if (WIFSIGNALED(status)) result.signal = WTERMSIG(status);
    }
    return result;
}

ScratchDir::ScratchDir() {
    std::string templ = (std::filesystem::temp_directory_path() / "utto-cmd-XXXXXX").string();
    if (mkdtemp(templ.data()) == nullptr)
        throw core::Error("cannot create a temporary folder " + templ);
    path_ = templ;
}

ScratchDir::~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
}

}  // namespace utto::models

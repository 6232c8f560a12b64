// Whole `utto` commands as processes (what a user and every script sees): wall time from spawn to
// exit, with the child's CPU time and peak resident memory as counters. Start-up is timed on
// commands that do nothing else (--version, a subcommand's --help).
#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <string>
#include <vector>

#include "bench_context.hpp"

extern char** environ;

namespace {

struct Child {
    double wall_s = 0.0, cpu_s = 0.0;
    long max_rss_kb = 0;
};

/// Runs `args` (argv[0] is the utto binary) with stdout and stderr to /dev/null.
Child Run(const std::vector<std::string>& args) {
    std::vector<char*> argv;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
    const auto start = std::chrono::steady_clock::now();
    pid_t pid = 0;
    if (posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ) != 0) {
        posix_spawn_file_actions_destroy(&actions);
        return {};
    }
    int status = 0;
    rusage usage{};
    wait4(pid, &status, 0, &usage);
    const auto end = std::chrono::steady_clock::now();
    posix_spawn_file_actions_destroy(&actions);
    Child c;
    c.wall_s = std::chrono::duration<double>(end - start).count();
    c.cpu_s = static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
              1e-6 * static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
    c.max_rss_kb = usage.ru_maxrss;
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) c.wall_s = -1.0;
    return c;
}

void Command(benchmark::State& state, const std::vector<std::string>& args) {
    double cpu = 0.0;
    long rss = 0;
    for (auto _ : state) {
        const Child c = Run(args);
        if (c.wall_s < 0) {
            state.SkipWithError("the command failed");
            return;
        }
        state.SetIterationTime(c.wall_s);
        cpu += c.cpu_s;
        rss = std::max(rss, c.max_rss_kb);
    }
    state.counters["child_cpu_s"] = benchmark::Counter(cpu, benchmark::Counter::kAvgIterations);
    state.counters["child_peak_rss_mb"] = static_cast<double>(rss) / 1024.0;
}

void BM_Version(benchmark::State& state) { Command(state, {UTTO_BINARY, "--version"}); }
void BM_EvalHelp(benchmark::State& state) { Command(state, {UTTO_BINARY, "eval", "--help"}); }
void BM_RefineHelp(benchmark::State& state) { Command(state, {UTTO_BINARY, "refine", "--help"}); }

BENCHMARK(BM_Version)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond)
    ->Iterations(10)
    ->Repetitions(5);
BENCHMARK(BM_EvalHelp)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond)
    ->Iterations(10)
    ->Repetitions(5);
BENCHMARK(BM_RefineHelp)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond)
    ->Iterations(10)
    ->Repetitions(5);

}  // namespace

UTTO_BENCHMARK_MAIN();

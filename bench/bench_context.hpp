#pragma once
// Describes the machine in every benchmark's JSON context.

#include <benchmark/benchmark.h>
#include <sys/resource.h>
#include <sys/utsname.h>
#include <tbb/info.h>

#include <cstdlib>
#include <fstream>
#include <string>

#include "heap.hpp"
#include "utto/core/version.hpp"

namespace utto::bench {

inline std::string CpuModel() {
    std::ifstream in("/proc/cpuinfo");
    std::string line;
    while (std::getline(in, line)) {
        if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
    }
    return "unknown";
}

inline std::string MemTotal() {
    std::ifstream in("/proc/meminfo");
    std::string line;
    std::getline(in, line);
    return line.substr(line.find(':') + 1);
}

/// This process's resource use so far, all threads: CPU seconds (user + system), system seconds
/// and minor page faults (the first-touch cost of fresh memory).
struct Usage {
    double cpu_s = 0.0, system_s = 0.0;
    long faults = 0;
    static Usage Now() {
        rusage u{};
        getrusage(RUSAGE_SELF, &u);
        const double system =
            static_cast<double>(u.ru_stime.tv_sec) + 1e-6 * static_cast<double>(u.ru_stime.tv_usec);
        return {static_cast<double>(u.ru_utime.tv_sec) +
                    1e-6 * static_cast<double>(u.ru_utime.tv_usec) + system,
                system, u.ru_minflt};
    }
};

/// CPU seconds used by all threads of this process so far (user + system).
inline double ProcessCpuSeconds() { return Usage::Now().cpu_s; }

/// Adds cpu model, core count, memory, kernel and utto version to the JSON context.
inline void DescribeMachine() {
    utsname u{};
    uname(&u);
    benchmark::AddCustomContext("cpu_model", CpuModel());
    benchmark::AddCustomContext("cores", std::to_string(tbb::info::default_concurrency()));
    benchmark::AddCustomContext("mem_total", MemTotal());
    benchmark::AddCustomContext("kernel", std::string(u.sysname) + " " + u.release);
    benchmark::AddCustomContext("utto_version", core::kVersion);
    const char* tunables = std::getenv("GLIBC_TUNABLES");
    benchmark::AddCustomContext("glibc_tunables", tunables ? tunables : "");
#if defined(__AVX512F__)
    benchmark::AddCustomContext("simd", "AVX-512");
#elif defined(__AVX2__)
    benchmark::AddCustomContext("simd", "AVX2+FMA");
#else
    benchmark::AddCustomContext("simd", "baseline");
#endif
}

}  // namespace utto::bench

/// A main() that describes the machine before running the registered benchmarks.
#define UTTO_BENCHMARK_MAIN()                                             \
    int main(int argc, char** argv) {                                     \
        utto::app::ConfigureHeap();                                       \
        utto::bench::DescribeMachine();                                   \
        benchmark::Initialize(&argc, argv);                               \
        if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1; \
        benchmark::RunSpecifiedBenchmarks();                              \
        benchmark::Shutdown();                                            \
        return 0;                                                         \
    }

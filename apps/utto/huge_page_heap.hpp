#pragma once
// The allocator set-up of the utto process (and of the benchmark programs): environment, /sys and
// exec, so it lives with the applications, not in the core.

#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <string>

namespace utto::app {

/// Called first thing in main(): re-executes the program once with glibc's allocator backing its
/// heap with transparent huge pages and keeping freed memory for reuse (GLIBC_TUNABLES=
/// glibc.malloc.hugetlb=1, mmap_max=0, trim_threshold at 1 TiB: large blocks come from the heap
/// and are not returned to the kernel on free). On VMs where first touching fresh memory costs
/// ~1 s per GB, a buffer freed by one stage then serves the next without new faults. Does nothing
/// when the hugetlb tunable is already set, when the kernel has THP off, or when UTTO_HUGE_PAGES=0.
inline void UseHugePageHeap(char** argv) {
    const char* opt = std::getenv("UTTO_HUGE_PAGES");
    if (opt && std::string(opt) == "0") return;
    const char* tunables = std::getenv("GLIBC_TUNABLES");
    std::string value = tunables ? tunables : "";
    if (value.find("glibc.malloc.hugetlb") != std::string::npos) return;
    std::ifstream thp("/sys/kernel/mm/transparent_hugepage/enabled");
    std::string mode;
    std::getline(thp, mode);
    if (mode.empty() || mode.find("[never]") != std::string::npos) return;
    const std::string ours =
        "glibc.malloc.hugetlb=1:glibc.malloc.mmap_max=0:glibc.malloc.trim_threshold=1099511627776";
    value = value.empty() ? ours : value + ":" + ours;
    if (setenv("GLIBC_TUNABLES", value.c_str(), 1) != 0) return;
    execv("/proc/self/exe", argv);
    unsetenv("GLIBC_TUNABLES");  // exec failed: carry on as we are
    if (tunables) setenv("GLIBC_TUNABLES", tunables, 1);
}

}  // namespace utto::app

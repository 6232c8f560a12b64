#pragma once
// The allocator set-up of the utto process (and of the benchmark programs), so it lives with the
// applications, not in the core.

#include <malloc.h>

#include <climits>
#include <cstdlib>
#include <string>

namespace utto::app {

/// Called first thing in main(): glibc's allocator keeps freed memory for reuse instead of
/// returning it to the kernel (large blocks come from the heap, M_MMAP_MAX = 0, and the heap is
/// trimmed only past 2 GiB free, M_TRIM_THRESHOLD). On VMs where first touching fresh memory
/// costs ~1 s per GB, a buffer freed by one stage then serves the next without new page faults.
/// The big buffers are advised onto transparent huge pages where they are allocated
/// (core::AdviseHugePages); backing the whole heap with them is the user's choice
/// (GLIBC_TUNABLES=glibc.malloc.hugetlb=1), as is any malloc tunable set there, which this leaves
/// alone. UTTO_HEAP=default keeps glibc's defaults.
inline void ConfigureHeap() {
    if (const char* opt = std::getenv("UTTO_HEAP"); opt != nullptr && std::string(opt) == "default")
        return;
    const char* tunables = std::getenv("GLIBC_TUNABLES");
    const std::string set = tunables != nullptr ? tunables : "";
    if (set.find("glibc.malloc.mmap_max") == std::string::npos) mallopt(M_MMAP_MAX, 0);
    if (set.find("glibc.malloc.trim_threshold") == std::string::npos)
        mallopt(M_TRIM_THRESHOLD, INT_MAX);
}

}  // namespace utto::app

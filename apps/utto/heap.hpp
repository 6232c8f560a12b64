#pragma once
// The allocator set-up of the utto process (and of the benchmark programs), so it lives with the
// applications, not in the core.

#include <malloc.h>
#include <unistd.h>

#include <climits>
#include <cstdlib>
#include <string>

#include "utto/core/memory.hpp"

namespace utto::app {

/// The main heap's first 1.75 GiB on transparent huge pages (what glibc.malloc.hugetlb=1 does for
/// the whole heap, which only an environment set before start-up can ask for): the heap is grown
/// once by a block freed at once, which stays with it (below the 2 GiB trim threshold), and the
/// range is advised. Nothing is touched: only what the process uses becomes resident, in 2 MiB
/// pages (one fault per 2 MiB instead of 512). Growth beyond the range gets ordinary pages; where
/// the kernel's THP mode is "never" the advice does nothing.
inline void AdviseHeapHugePages() {
    constexpr size_t kHugeHeapBytes = size_t{7} << 28;  // below M_TRIM_THRESHOLD = INT_MAX
    auto* begin = static_cast<char*>(sbrk(0));
    void* block = std::malloc(kHugeHeapBytes);
    if (block == nullptr) return;
    std::free(block);
    auto* end = static_cast<char*>(sbrk(0));
    if (end > begin) core::AdviseHugePages(begin, static_cast<size_t>(end - begin));
}

/// Called first thing in main(): glibc's allocator keeps freed memory for reuse instead of
/// returning it to the kernel (large blocks come from the heap, M_MMAP_MAX = 0, and the heap is
/// trimmed only past 2 GiB free, M_TRIM_THRESHOLD). On VMs where first touching fresh memory
/// costs ~1 s per GB, a buffer freed by one stage then serves the next without new page faults.
/// The heap's first 1.75 GiB are advised onto transparent huge pages (AdviseHeapHugePages), as
/// are the big buffers where they are allocated (core::AdviseHugePages). Any malloc tunable the
/// user sets in GLIBC_TUNABLES is left alone (with mmap_max, trim_threshold or hugetlb set there,
/// the heap is not advised). UTTO_HEAP=default keeps glibc's defaults.
inline void ConfigureHeap() {
    if (const char* opt = std::getenv("UTTO_HEAP"); opt != nullptr && std::string(opt) == "default")
        return;
    const char* tunables = std::getenv("GLIBC_TUNABLES");
    const std::string set = tunables != nullptr ? tunables : "";
    const bool mmap_set = set.find("glibc.malloc.mmap_max") != std::string::npos;
    const bool trim_set = set.find("glibc.malloc.trim_threshold") != std::string::npos;
    if (!mmap_set) mallopt(M_MMAP_MAX, 0);
    if (!trim_set) mallopt(M_TRIM_THRESHOLD, INT_MAX);
    if (!mmap_set && !trim_set && set.find("glibc.malloc.hugetlb") == std::string::npos)
        AdviseHeapHugePages();
}

}  // namespace utto::app

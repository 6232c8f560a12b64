#pragma once
// Large per-vertex arrays: ask the kernel for transparent huge pages before first touch, which
// cuts page-fault time on big V x d matrices severalfold on virtual machines.

#include <cstddef>

namespace utto {

/// madvise(MADV_HUGEPAGE) on the whole 2 MiB pages inside [p, p + bytes); a no-op if unsupported.
void AdviseHugePages(void* p, size_t bytes);

/// Same for a contiguous Eigen matrix or vector.
template <typename M>
void AdviseHugePages(M& m) {
    AdviseHugePages(static_cast<void*>(m.data()), static_cast<size_t>(m.size()) * sizeof(typename M::Scalar));
}

/// Called first thing in main(): re-executes the program once with glibc's allocator backing its
/// heap with transparent huge pages and keeping freed memory for reuse (GLIBC_TUNABLES=
/// glibc.malloc.hugetlb=1, mmap_max=0, trim_threshold at 1 TiB: large blocks come from the heap
/// and are not returned to the kernel on free). On VMs where first touching fresh memory costs
/// ~1 s per GB, a buffer freed by one stage then serves the next without new faults. Does nothing
/// when the hugetlb tunable is already set, when the kernel has THP off, or when UTTO_HUGE_PAGES=0.
void UseHugePageHeap(char** argv);

}  // namespace utto

#pragma once
// Large per-vertex arrays: ask the kernel for transparent huge pages before first touch, which
// cuts page-fault time on big V x d matrices severalfold on virtual machines.

#include <cstddef>

namespace utto::core {

/// madvise(MADV_HUGEPAGE) on the whole 2 MiB pages inside [p, p + bytes); a no-op if unsupported.
void AdviseHugePages(void* p, size_t bytes);

/// Same for a contiguous Eigen matrix or vector.
template <typename M>
void AdviseHugePages(M& m) {
    AdviseHugePages(static_cast<void*>(m.data()),
                    static_cast<size_t>(m.size()) * sizeof(typename M::Scalar));
}

}  // namespace utto::core

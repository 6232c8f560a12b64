#pragma once
// The thread count belongs to the pipeline: all parallel work runs inside one task arena.

#include <functional>

namespace utto::pipelines {

/// Runs `fn` inside a TBB task arena of `threads` workers (0 = all cores).
void RunInArena(int threads, const std::function<void()>& fn);

}  // namespace utto::pipelines

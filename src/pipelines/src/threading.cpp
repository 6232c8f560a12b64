#include "utto/pipelines/threading.hpp"

#include <tbb/info.h>
#include <tbb/task_arena.h>

namespace utto::pipelines {

void RunInArena(int threads, const std::function<void()>& fn) {
    const int n = threads > 0 ? threads : tbb::info::default_concurrency();
    tbb::task_arena arena(n);
    arena.execute(fn);
}

}  // namespace utto::pipelines

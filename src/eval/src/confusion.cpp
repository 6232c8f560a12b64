#include "utto/eval/confusion.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <numeric>

#include "utto/core/error.hpp"

namespace utto::eval {

ConfusionMatrix ConfusionMatrix::Zero(int num_classes) {
    ConfusionMatrix m;
    m.num_classes = num_classes;
    m.counts.assign(static_cast<size_t>(num_classes) * static_cast<size_t>(num_classes + 2), 0);
    return m;
}

void ConfusionMatrix::Add(const ConfusionMatrix& other) {
    if (other.num_classes != num_classes || other.counts.size() != counts.size()) {
        throw core::Error("confusion matrices of " + std::to_string(num_classes) + " and " +
                          std::to_string(other.num_classes) + " classes cannot be added");
    }
    for (size_t i = 0; i < counts.size(); ++i) counts[i] += other.counts[i];
    ignored += other.ignored;
}

int64_t ConfusionMatrix::Evaluated() const {
    return std::accumulate(counts.begin(), counts.end(), int64_t{0});
}

int64_t FindInvalidId(std::span<const int32_t> ids, const LabelSet& set, bool allow_miss) {
    for (size_t i = 0; i < ids.size(); ++i) {
        const int32_t id = ids[i];
        if (id >= 0 && id <= set.max_id) continue;
        if (allow_miss && id == kMissLabel) continue;
        return static_cast<int64_t>(i);
    }
    return -1;
}

ConfusionMatrix Accumulate(std::span<const int32_t> gt, std::span<const int32_t> pred,
                           const LabelSet& set) {
    if (gt.size() != pred.size()) {
        throw core::Error("Accumulate: " + std::to_string(gt.size()) + " ground-truth labels but " +
                          std::to_string(pred.size()) + " predictions");
    }
    if (FindInvalidId(gt, set, false) >= 0 || FindInvalidId(pred, set, true) >= 0) {
        throw core::Error("Accumulate: ids outside 0.." + std::to_string(set.max_id) + " of " +
                          set.name);
    }
    const int c = set.NumClasses();
    const std::vector<int> index = set.IndexTable();
    const size_t n = gt.size();
    // At most 64 blocks of at least 64k vertices: a fixed partition, so the sum is the same on
    // every run and thread count.
    constexpr size_t kMinBlock = size_t{1} << 16;
    const size_t blocks = std::clamp<size_t>((n + kMinBlock - 1) / kMinBlock, 1, 64);
    const size_t block = (n + blocks - 1) / blocks;
    std::vector<ConfusionMatrix> partial(blocks, ConfusionMatrix::Zero(c));
    tbb::parallel_for(size_t{0}, blocks, [&](size_t b) {
        ConfusionMatrix& m = partial[b];
        const int cols = m.Cols();
        const size_t end = std::min(n, (b + 1) * block);
        for (size_t i = b * block; i < end; ++i) {
            const int g = index[static_cast<size_t>(gt[i])];
            if (g < 0) {
                ++m.ignored;
                continue;
            }
            const int32_t p = pred[i];
            int col = m.MissCol();
            if (p != kMissLabel) {
                const int pi = index[static_cast<size_t>(p)];
                col = pi >= 0 ? pi : m.OutsideCol();
            }
            ++m.counts[static_cast<size_t>(g) * static_cast<size_t>(cols) +
                       static_cast<size_t>(col)];
        }
    });
    ConfusionMatrix total = ConfusionMatrix::Zero(c);
    for (const auto& m : partial) total.Add(m);
    return total;
}

}  // namespace utto::eval

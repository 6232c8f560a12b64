#pragma once
// Nearest-vertex label transfer from a prediction's vertex set to the reference mesh
// (docs/method.md §3, following ScanNet's protocol): every reference vertex takes the label of its
// nearest predicted vertex; beyond the distance cap it becomes a miss (kMissLabel).

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "utto/core/types.hpp"

namespace utto::eval {

struct TransferOptions {
    double max_distance = 0.05;  ///< metres; 0 disables the cap
    int leaf_size = 32;          ///< leaf size of the fallback kd-tree

    /// Throws ConfigError naming the field and the violated bound.
    void Validate() const;
};

struct TransferSummary {
    int64_t queries = 0;         ///< reference vertices
    int64_t missed = 0;          ///< beyond max_distance
    double mean_distance = 0.0;  ///< over transferred (non-missed) vertices, metres
    double max_distance = 0.0;   ///< largest transferred distance, metres

    /// "1000000 vertices, 12 missed, mean 0.004 m, max 0.049 m".
    [[nodiscard]] std::string BriefReport() const;
};

/// Labels of `reference` taken from the nearest vertex of `source` within the cap (inclusive); of
/// equally near vertices, the one with the smallest index. A uniform grid of cells at least the cap
/// wide answers almost every query from the 3 x 3 x 3 cells around it, in parallel; the queries it
/// cannot certify (no cap, or rounding at a block's face) go to a nanoflann k-d tree under the same
/// rule. The distance reductions run in index order. `source_labels` has one id per source vertex.
std::vector<int32_t> TransferLabels(const core::Points3f& reference, const core::Points3f& source,
                                    std::span<const int32_t> source_labels,
                                    const TransferOptions& options,
                                    TransferSummary* summary = nullptr);

}  // namespace utto::eval

#pragma once
// The confusion matrix of one evaluation or of a whole split (docs/method.md §3): rows are the
// ground-truth classes of a label set, columns the predicted classes plus two extra columns,
// "outside" (a predicted id of the id space that the label set does not evaluate) and "miss" (no
// predicted vertex within the transfer distance). Ground truth outside the label set is skipped
// and only counted.

#include <cstdint>
#include <span>
#include <vector>

#include "utto/eval/label_set.hpp"

namespace utto::eval {

/// Label value of a ground-truth vertex that received no prediction (beyond the distance cap).
inline constexpr int32_t kMissLabel = -1;

struct ConfusionMatrix {
    int num_classes = 0;
    std::vector<int64_t> counts;  ///< row-major C x (C + 2)
    int64_t ignored = 0;          ///< ground-truth vertices whose id is not evaluated

    /// An all-zero matrix for C classes.
    static ConfusionMatrix Zero(int num_classes);
    /// Columns per row: the classes, then outside, then miss.
    [[nodiscard]] int Cols() const { return num_classes + 2; }
    /// Column of predictions outside the label set.
    [[nodiscard]] int OutsideCol() const { return num_classes; }
    /// Column of reference vertices without a prediction within the distance cap.
    [[nodiscard]] int MissCol() const { return num_classes + 1; }
    /// Count of ground-truth class `gt_class` (row) predicted as column `col`.
    [[nodiscard]] int64_t At(int gt_class, int col) const {
        return counts[static_cast<size_t>(gt_class) * static_cast<size_t>(Cols()) +
                      static_cast<size_t>(col)];
    }
    /// Adds another matrix of the same size (split aggregation); throws Error on a size mismatch.
    void Add(const ConfusionMatrix& other);
    /// Ground-truth vertices of evaluated classes (the sum of all cells).
    [[nodiscard]] int64_t Evaluated() const;
};

/// Index of the first id in `ids` outside 0..max_id of the label set (kMissLabel allowed when
/// `allow_miss`), or -1 when every id is valid.
int64_t FindInvalidId(std::span<const int32_t> ids, const LabelSet& set, bool allow_miss);

/// Counts ground truth against predictions, vertex by vertex (same length, ids validated with
/// FindInvalidId; throws Error otherwise). Parallel over fixed blocks, summed in block order.
ConfusionMatrix Accumulate(std::span<const int32_t> gt, std::span<const int32_t> pred,
                           const LabelSet& set);

}  // namespace utto::eval

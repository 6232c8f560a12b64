#pragma once
// Per-class IoU and accuracy, mIoU and mAcc from a confusion matrix, in the two conventions of
// docs/method.md §3.
//
// Both conventions: ground truth outside the label set is skipped; a prediction outside the label
// set or a miss is a false negative of the true class; IoU_c = TP / (TP + FP + FN) and
// Acc_c = TP / (ground-truth points of c).
// - scannet (the official benchmark script): a class enters mIoU whenever its IoU is defined
//   (TP + FP + FN > 0), so a class absent from the ground truth but predicted scores IoU 0; a class
//   neither present nor predicted has an undefined IoU (the script's NaN) and is left out. mAcc
//   averages the classes with ground-truth points (accuracy is undefined otherwise).
// - openscene: classes without ground-truth points are left out of both means. (OpenScene's own
//   metric.py divides the sums by the number of all classes; docs/method.md §3 leaves them out.)

#include <cstdint>
#include <string>
#include <vector>

#include "utto/eval/confusion.hpp"
#include "utto/eval/label_set.hpp"

namespace utto::eval {

enum class Convention { kScanNet, kOpenScene };

/// "scannet" or "openscene".
std::string ConventionName(Convention c);
/// Parses "scannet" / "openscene"; throws ConfigError naming `field` otherwise.
Convention ParseConvention(const std::string& name, const std::string& field = "--convention");

struct ClassMetrics {
    int id = 0;
    std::string name;
    int64_t gt_points = 0;  ///< TP + FN: ground-truth vertices of the class
    int64_t tp = 0, fp = 0, fn = 0;
    double iou = 0.0;       ///< NaN when TP + FP + FN = 0
    double accuracy = 0.0;  ///< NaN when the class has no ground-truth points
    bool in_mean_iou = false;
    bool in_mean_accuracy = false;
};

struct Metrics {
    Convention convention = Convention::kScanNet;
    double mean_iou = 0.0;          ///< fraction in [0, 1]; NaN when no class enters the mean
    double mean_accuracy = 0.0;     ///< fraction in [0, 1]; NaN when no class enters the mean
    double overall_accuracy = 0.0;  ///< sum TP / evaluated points
    int64_t evaluated = 0;          ///< ground-truth vertices of evaluated classes
    int64_t ignored = 0;            ///< ground-truth vertices skipped (not evaluated)
    int64_t outside = 0;            ///< evaluated vertices predicted outside the label set
    int64_t missed = 0;             ///< evaluated vertices without a prediction in range
    std::vector<ClassMetrics> classes;

    /// "mIoU 45.21 mAcc 60.02 (scannet, 20 classes, 81369 points)".
    [[nodiscard]] std::string BriefReport() const;
};

/// Computes every metric of `m` under `convention`; means are reduced in class order.
Metrics ComputeMetrics(const ConfusionMatrix& m, const LabelSet& set, Convention convention);

}  // namespace utto::eval

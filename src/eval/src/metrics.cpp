#include "utto/eval/metrics.hpp"

#include <cmath>
#include <cstdio>
#include <limits>

#include "utto/core/error.hpp"

namespace utto::eval {

std::string ConventionName(Convention c) {
    return c == Convention::kScanNet ? "scannet" : "openscene";
}

Convention ParseConvention(const std::string& name, const std::string& field) {
    if (name == "scannet") return Convention::kScanNet;
    if (name == "openscene") return Convention::kOpenScene;
    throw core::ConfigError(field + " = '" + name + "': expected 'scannet' or 'openscene'");
}

std::string Metrics::BriefReport() const {
    char buf[160];
    std::snprintf(buf, sizeof(buf), "mIoU %.2f mAcc %.2f (%s, %zu classes, %lld points)",
                  100.0 * mean_iou, 100.0 * mean_accuracy, ConventionName(convention).c_str(),
                  classes.size(), static_cast<long long>(evaluated));
    return buf;
}

Metrics ComputeMetrics(const ConfusionMatrix& m, const LabelSet& set, Convention convention) {
    const int c = m.num_classes;
    if (c != set.NumClasses()) {
        throw core::Error("confusion matrix of " + std::to_string(c) + " classes for label set " +
                          set.name + " of " + std::to_string(set.NumClasses()));
    }
    const double nan = std::numeric_limits<double>::quiet_NaN();
    Metrics out;
    out.convention = convention;
    out.ignored = m.ignored;
    std::vector<int64_t> predicted(static_cast<size_t>(c), 0);
    for (int g = 0; g < c; ++g) {
        for (int p = 0; p < c; ++p) predicted[static_cast<size_t>(p)] += m.At(g, p);
        out.outside += m.At(g, m.OutsideCol());
        out.missed += m.At(g, m.MissCol());
    }
    double sum_iou = 0.0, sum_acc = 0.0;
    int n_iou = 0, n_acc = 0;
    int64_t sum_tp = 0;
    for (int k = 0; k < c; ++k) {
        ClassMetrics cm;
        cm.id = set.ids[static_cast<size_t>(k)];
        cm.name = set.names[static_cast<size_t>(k)];
        for (int col = 0; col < m.Cols(); ++col) cm.gt_points += m.At(k, col);
        cm.tp = m.At(k, k);
        cm.fn = cm.gt_points - cm.tp;
        cm.fp = predicted[static_cast<size_t>(k)] - cm.tp;
        const int64_t denom = cm.tp + cm.fp + cm.fn;
        cm.iou = denom > 0 ? static_cast<double>(cm.tp) / static_cast<double>(denom) : nan;
        cm.accuracy =
            cm.gt_points > 0 ? static_cast<double>(cm.tp) / static_cast<double>(cm.gt_points) : nan;
        if (convention == Convention::kScanNet) {
            cm.in_mean_iou = denom > 0;
        } else {
            cm.in_mean_iou = cm.gt_points > 0;
        }
        cm.in_mean_accuracy = cm.gt_points > 0;
        if (cm.in_mean_iou) {
            sum_iou += cm.iou;
            ++n_iou;
        }
        if (cm.in_mean_accuracy) {
            sum_acc += cm.accuracy;
            ++n_acc;
        }
        sum_tp += cm.tp;
        out.evaluated += cm.gt_points;
        out.classes.push_back(std::move(cm));
    }
    out.mean_iou = n_iou > 0 ? sum_iou / n_iou : nan;
    out.mean_accuracy = n_acc > 0 ? sum_acc / n_acc : nan;
    out.overall_accuracy =
        out.evaluated > 0 ? static_cast<double>(sum_tp) / static_cast<double>(out.evaluated) : nan;
    return out;
}

}  // namespace utto::eval

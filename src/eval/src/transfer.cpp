#include "utto/eval/transfer.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <cstdio>
#include <nanoflann.hpp>

#include "utto/core/error.hpp"
#include "utto/eval/confusion.hpp"

namespace utto::eval {
namespace {

/// nanoflann dataset adaptor over a row-major V x 3 float matrix.
struct PointsAdaptor {
    const Points3f& points;
    [[nodiscard]] size_t kdtree_get_point_count() const { return static_cast<size_t>(points.rows()); }
    [[nodiscard]] float kdtree_get_pt(size_t i, size_t dim) const {
        return points(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(dim));
    }
    template <class Box>
    bool kdtree_get_bbox(Box&) const {
        return false;
    }
};

using KdTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, PointsAdaptor>,
                                                   PointsAdaptor, 3, uint32_t>;

}  // namespace

void TransferOptions::Validate() const {
    if (!(max_distance >= 0.0) || !std::isfinite(max_distance)) {
        throw ConfigError("transfer.max_distance = " + std::to_string(max_distance) +
                          ": must be finite and >= 0 (0 disables the cap)");
    }
    if (leaf_size < 1) throw ConfigError("transfer.leaf_size = " + std::to_string(leaf_size) + ": must be >= 1");
}

std::string TransferSummary::BriefReport() const {
    char buf[160];
    std::snprintf(buf, sizeof(buf), "%lld vertices, %lld missed, mean %.4f m, max %.4f m",
                  static_cast<long long>(queries), static_cast<long long>(missed), mean_distance, max_distance);
    return buf;
}

std::vector<int32_t> TransferLabels(const Points3f& reference, const Points3f& source,
                                    std::span<const int32_t> source_labels, const TransferOptions& options,
                                    TransferSummary* summary) {
    options.Validate();
    if (static_cast<int64_t>(source_labels.size()) != source.rows()) {
        throw Error("TransferLabels: " + std::to_string(source_labels.size()) + " labels for " +
                    std::to_string(source.rows()) + " source vertices");
    }
    if (source.rows() == 0) throw Error("TransferLabels: the source has no vertices");
    if (source.rows() > static_cast<int64_t>(UINT32_MAX)) throw Error("TransferLabels: too many source vertices");
    const PointsAdaptor adaptor{source};
    const KdTree tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(static_cast<size_t>(options.leaf_size)));

    const auto n = static_cast<size_t>(reference.rows());
    std::vector<int32_t> labels(n, kMissLabel);
    std::vector<float> dist2(n, 0.0f);
    const double cap2 = options.max_distance * options.max_distance;
    const bool capped = options.max_distance > 0.0;
    tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 1024), [&](const tbb::blocked_range<size_t>& r) {
        for (size_t i = r.begin(); i != r.end(); ++i) {
            const float q[3] = {reference(static_cast<Eigen::Index>(i), 0), reference(static_cast<Eigen::Index>(i), 1),
                                reference(static_cast<Eigen::Index>(i), 2)};
            uint32_t idx = 0;
            float d2 = 0.0f;
            tree.knnSearch(q, 1, &idx, &d2);
            dist2[i] = d2;
            if (!capped || static_cast<double>(d2) <= cap2) labels[i] = source_labels[idx];
        }
    });
    if (summary != nullptr) {
        TransferSummary s;
        s.queries = static_cast<int64_t>(n);
        double sum = 0.0;
        for (size_t i = 0; i < n; ++i) {
            if (capped && static_cast<double>(dist2[i]) > cap2) {
                ++s.missed;
                continue;
            }
            const double d = std::sqrt(static_cast<double>(dist2[i]));
            sum += d;
            s.max_distance = std::max(s.max_distance, d);
        }
        const int64_t kept = s.queries - s.missed;
        s.mean_distance = kept > 0 ? sum / static_cast<double>(kept) : 0.0;
        *summary = s;
    }
    return labels;
}

}  // namespace utto::eval

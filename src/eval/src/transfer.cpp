#include "utto/eval/transfer.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <nanoflann.hpp>

#include "utto/core/error.hpp"
#include "utto/core/spatial_order.hpp"
#include "utto/eval/confusion.hpp"

namespace utto::eval {
namespace {

/// nanoflann dataset adaptor over a row-major V x 3 float matrix.
struct PointsAdaptor {
    const core::Points3f& points;
    [[nodiscard]] size_t kdtree_get_point_count() const {
        return static_cast<size_t>(points.rows());
    }
    [[nodiscard]] float kdtree_get_pt(size_t i, size_t dim) const {
        return points(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(dim));
    }
    template <class Box>
    bool kdtree_get_bbox(Box&) const {
        return false;
    }
};

using KdTree =
    nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, PointsAdaptor>,
                                        PointsAdaptor, 3, uint32_t>;

/// nanoflann result set for the single nearest point within a squared radius: the radius prunes
/// the search from the start, and equal distances go to the smaller index (deterministic).
class NearestWithin {
  public:
    explicit NearestWithin(float max_dist2) : best_dist2_(max_dist2) {}
    [[nodiscard]] size_t size() const { return found() ? 1 : 0; }
    [[nodiscard]] bool full() const { return found(); }
    bool addPoint(float dist2, uint32_t index) {
        if (dist2 < best_dist2_ || (dist2 == best_dist2_ && index < best_index_)) {
            best_dist2_ = dist2;
            best_index_ = index;
        }
        return true;
    }
    [[nodiscard]] float worstDist() const { return best_dist2_; }
    [[nodiscard]] bool found() const { return best_index_ != UINT32_MAX; }
    [[nodiscard]] uint32_t index() const { return best_index_; }

  private:
    float best_dist2_;
    uint32_t best_index_ = UINT32_MAX;
};

/// The core's Morton vertex order (utto/core/spatial_order.hpp) as unsigned indices for the tree.
std::vector<uint32_t> MortonOrderU32(const core::Points3f& p) {
    const std::vector<int32_t> order = utto::core::MortonOrder(p);
    return {order.begin(), order.end()};
}

}  // namespace

void TransferOptions::Validate() const {
    if (!(max_distance >= 0.0) || !std::isfinite(max_distance)) {
        throw core::ConfigError("transfer.max_distance = " + std::to_string(max_distance) +
                                ": must be finite and >= 0 (0 disables the cap)");
    }
    if (leaf_size < 1)
        throw core::ConfigError("transfer.leaf_size = " + std::to_string(leaf_size) +
                                ": must be >= 1");
}

std::string TransferSummary::BriefReport() const {
    char buf[160];
    std::snprintf(buf, sizeof(buf), "%lld vertices, %lld missed, mean %.4f m, max %.4f m",
                  static_cast<long long>(queries), static_cast<long long>(missed), mean_distance,
                  max_distance);
    return buf;
}

std::vector<int32_t> TransferLabels(const core::Points3f& reference, const core::Points3f& source,
                                    std::span<const int32_t> source_labels,
                                    const TransferOptions& options, TransferSummary* summary) {
    options.Validate();
    if (static_cast<int64_t>(source_labels.size()) != source.rows()) {
        throw core::Error("TransferLabels: " + std::to_string(source_labels.size()) +
                          " labels for " + std::to_string(source.rows()) + " source vertices");
    }
    if (source.rows() == 0) throw core::Error("TransferLabels: the source has no vertices");
    if (source.rows() > static_cast<int64_t>(UINT32_MAX))
        throw core::Error("TransferLabels: too many source vertices");
    // The source is copied in Morton order (with its labels) so that tree leaves are contiguous in
    // memory, and the queries run in Morton order so that consecutive queries share tree paths.
    const std::vector<uint32_t> source_order = MortonOrderU32(source);
    core::Points3f sorted(source.rows(), 3);
    std::vector<int32_t> sorted_labels(source_order.size());
    for (size_t i = 0; i < source_order.size(); ++i) {
        sorted.row(static_cast<Eigen::Index>(i)) = source.row(source_order[i]);
        sorted_labels[i] = source_labels[source_order[i]];
    }
    const PointsAdaptor adaptor{sorted};
    const KdTree tree(
        3, adaptor,
        nanoflann::KDTreeSingleIndexAdaptorParams(static_cast<size_t>(options.leaf_size)));

    const auto n = static_cast<size_t>(reference.rows());
    const std::vector<uint32_t> query_order = MortonOrderU32(reference);
    std::vector<int32_t> labels(n, kMissLabel);
    std::vector<float> dist2(n, 0.0f);
    // The squared cap in float; NearestWithin keeps a vertex exactly at the cap (equal distance).
    const float bound = options.max_distance > 0.0
                            ? static_cast<float>(options.max_distance * options.max_distance)
                            : std::numeric_limits<float>::max();
    const nanoflann::SearchParams params;
    tbb::parallel_for(
        tbb::blocked_range<size_t>(0, n, 1024), [&](const tbb::blocked_range<size_t>& r) {
            for (size_t k = r.begin(); k != r.end(); ++k) {
                const uint32_t i = query_order[k];
                const auto row = static_cast<Eigen::Index>(i);
                const float q[3] = {reference(row, 0), reference(row, 1), reference(row, 2)};
                NearestWithin nearest(bound);
                tree.findNeighbors(nearest, q, params);
                if (nearest.found()) {
                    dist2[i] = nearest.worstDist();
                    labels[i] = sorted_labels[nearest.index()];
                } else {
                    dist2[i] =
                        std::numeric_limits<float>::infinity();  // a miss: nothing within the cap
                }
            }
        });
    if (summary != nullptr) {
        TransferSummary s;
        s.queries = static_cast<int64_t>(n);
        double sum = 0.0;
        for (size_t i = 0; i < n; ++i) {
            if (!std::isfinite(dist2[i])) {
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

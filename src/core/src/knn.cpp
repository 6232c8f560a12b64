#include "utto/core/knn.hpp"

#include <tbb/parallel_for.h>

#include <nanoflann.hpp>

#include "grid_knn.hpp"
#include "utto/core/error.hpp"

namespace utto::core {

namespace {
struct RowMajorCloud {
    const float* data;
    int64_t n;
    int dim;
    [[nodiscard]] size_t kdtree_get_point_count() const { return static_cast<size_t>(n); }
    [[nodiscard]] float kdtree_get_pt(size_t i, size_t d) const {
        return data[i * static_cast<size_t>(dim) + d];
    }
    template <class BBox>
    bool kdtree_get_bbox(BBox& /*bb*/) const {
        return false;
    }
};
constexpr int64_t kGridMinPoints = 2048;  // below this the tree alone is as fast

using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, RowMajorCloud>,
                                                 RowMajorCloud, -1, uint32_t>;
}  // namespace

struct KdTree::Impl {
    RowMajorCloud cloud;
    Tree tree;
    Impl(const float* p, int64_t n, int dim)
        : cloud{p, n, dim},
          tree(static_cast<size_t>(dim), cloud, nanoflann::KDTreeSingleIndexAdaptorParams(16)) {}
};

KdTree::KdTree(const float* points, int64_t n, int dim) : n_(n), dim_(dim) {
    if (dim < 1) throw Error("KdTree: dimension must be >= 1, got " + std::to_string(dim));
    if (n > INT32_MAX)
        throw Error("KdTree: at most 2^31-1 points are supported, got " + std::to_string(n));
    impl_ = std::make_unique<Impl>(points, n, dim);
}

KdTree::~KdTree() = default;

int KdTree::Knn(const float* query, int k, int32_t* index, float* sqdist) const {
    if (n_ == 0 || k <= 0) return 0;
    static_assert(sizeof(int32_t) == sizeof(uint32_t));
    // Indices fit in int32 (checked at construction), so the unsigned results are reinterpreted in
    // place.
    auto* out = reinterpret_cast<uint32_t*>(index);
    const size_t found = impl_->tree.knnSearch(query, static_cast<size_t>(k), out, sqdist);
    return static_cast<int>(found);
}

void KdTree::Radius(const float* query, float radius, std::vector<int32_t>* index,
                    std::vector<float>* sqdist) const {
    std::vector<std::pair<uint32_t, float>> hits;
    nanoflann::SearchParams params;
    params.sorted = true;
    impl_->tree.radiusSearch(query, radius * radius, hits, params);
    index->resize(hits.size());
    sqdist->resize(hits.size());
    for (size_t i = 0; i < hits.size(); ++i) {
        (*index)[i] = static_cast<int32_t>(hits[i].first);
        (*sqdist)[i] = hits[i].second;
    }
}

namespace {

/// n lists of k entries, none found yet.
KnnLists EmptyLists(int64_t n, int k) {
    if (k < 1) throw ConfigError("knn.k = " + std::to_string(k) + ": must be >= 1");
    KnnLists out;
    out.num_queries = n;
    out.k = k;
    out.index.assign(static_cast<size_t>(n) * static_cast<size_t>(k), -1);
    out.sqdist.assign(out.index.size(), 0.0f);
    return out;
}

}  // namespace

KnnLists KnnSelf(const float* points, int64_t n, int dim, int k) {
    if (n == 0) return EmptyLists(n, k);
    const KdTree tree(points, n, dim);
    return KnnSelf(points, n, dim, k, tree);
}

KnnLists KnnSelf(const float* points, int64_t n, int dim, int k, const KdTree& tree) {
    if (tree.size() != n || tree.dim() != dim)
        throw Error("KnnSelf: the kd-tree holds " + std::to_string(tree.size()) +
                    " points of dimension " + std::to_string(tree.dim()) + ", not the " +
                    std::to_string(n) + " of dimension " + std::to_string(dim) + " searched");
    KnnLists out = EmptyLists(n, k);
    if (n == 0) return out;
    if (n >= kGridMinPoints && detail::GridKnnSelf(points, n, dim, k, tree, &out)) return out;
    tbb::parallel_for(
        tbb::blocked_range<int64_t>(0, n, 1024), [&](const tbb::blocked_range<int64_t>& r) {
            std::vector<int32_t> idx(static_cast<size_t>(k) + 1);
            std::vector<float> d2(static_cast<size_t>(k) + 1);
            for (int64_t i = r.begin(); i != r.end(); ++i) {
                const int found = tree.Knn(points + i * dim, k + 1, idx.data(), d2.data());
                int w = 0;
                const size_t base = static_cast<size_t>(i) * static_cast<size_t>(k);
                for (int j = 0; j < found && w < k; ++j) {
                    if (idx[static_cast<size_t>(j)] == i) continue;  // the query itself
                    out.index[base + static_cast<size_t>(w)] = idx[static_cast<size_t>(j)];
                    out.sqdist[base + static_cast<size_t>(w)] = d2[static_cast<size_t>(j)];
                    ++w;
                }
            }
        });
    return out;
}

}  // namespace utto::core

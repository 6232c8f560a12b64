#pragma once
// k-nearest-neighbour search on row-major float point sets (kd-tree, nanoflann).

#include <cstdint>
#include <memory>
#include <vector>

namespace utto::core {

/// Directed k-NN lists: for query i, neighbours index[i*k + j] at squared distance sqdist[i*k + j],
/// sorted by distance; entries beyond the number found hold index -1.
struct KnnLists {
    int64_t num_queries = 0;
    int k = 0;
    std::vector<int32_t> index;
    std::vector<float> sqdist;
};

/// A kd-tree over `n` points of dimension `dim` stored row-major at `points` (not copied: the
/// caller keeps them alive). Queries are thread-safe.
class KdTree {
  public:
    KdTree(const float* points, int64_t n, int dim);
    ~KdTree();
    KdTree(const KdTree&) = delete;
    KdTree& operator=(const KdTree&) = delete;

    /// The k nearest points to `query`; returns how many were found (< k only if n < k).
    int Knn(const float* query, int k, int32_t* index, float* sqdist) const;
    /// All points within `radius` of `query`, sorted by distance.
    void Radius(const float* query, float radius, std::vector<int32_t>* index,
                std::vector<float>* sqdist) const;

    [[nodiscard]] int64_t size() const { return n_; }
    [[nodiscard]] int dim() const { return dim_; }

  private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
    int64_t n_;
    int dim_;
};

/// k nearest neighbours of every point among the others (the point itself excluded), in parallel.
KnnLists KnnSelf(const float* points, int64_t n, int dim, int k);
/// The same with a kd-tree the caller already built over these points (one tree serves several
/// searches of one point set).
KnnLists KnnSelf(const float* points, int64_t n, int dim, int k, const KdTree& tree);

}  // namespace utto::core

#include "utto/models/context_features.hpp"

#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <memory>
#include <numeric>
#include <span>
#include <utility>

#include "utto/core/error.hpp"
#include "utto/core/knn.hpp"
#include "utto/core/median_distance.hpp"

namespace utto::models {
namespace {

struct Edge {
    float w;
    int32_t a, b;
    bool operator<(const Edge& o) const {
        if (w != o.w) return w < o.w;
        if (a != o.a) return a < o.a;
        return b < o.b;
    }
};

class DisjointSets {
  public:
    explicit DisjointSets(int64_t n) : parent_(size_t(n)), size_(size_t(n), 1) {
        std::iota(parent_.begin(), parent_.end(), 0);
    }
    int32_t Find(int32_t x) {
        while (parent_[size_t(x)] != x) {
            parent_[size_t(x)] = parent_[size_t(parent_[size_t(x)])];
            x = parent_[size_t(x)];
        }
        return x;
    }
    // Joins two roots; the smaller index stays the root (deterministic).
    int32_t Join(int32_t a, int32_t b) {
        if (b < a) std::swap(a, b);
        parent_[size_t(b)] = a;
        size_[size_t(a)] += size_[size_t(b)];
        return a;
    }
    [[nodiscard]] int32_t Size(int32_t root) const { return size_[size_t(root)]; }

  private:
    std::vector<int32_t> parent_;
    std::vector<int32_t> size_;
};

// Undirected k-NN edges no longer than max(link_voxels voxel sizes, 1.5 spacings), each once,
// weighted by 1 - |n_a . n_b| (1 when a normal is zero), sorted by weight, then by endpoints.
struct Graph {
    std::vector<Edge> edges;
    float spacing = 0.0f;  // max(voxel size, median distance from a voxel to its nearest)
};

Graph GraphEdges(const VoxelGrid& g, const core::Points3f& normals, const ContextOptions& o,
                 const core::KdTree* tree) {
    const int64_t n = g.NumVoxels();
    const core::KnnLists knn = tree != nullptr ? core::KnnSelf(g.centroids.data(), n, 3, o.k, *tree)
                                               : core::KnnSelf(g.centroids.data(), n, 3, o.k);
    std::vector<float> nearest;
    nearest.reserve(static_cast<size_t>(n));
    for (int64_t i = 0; i < n; ++i) {
        if (knn.index[size_t(i * knn.k)] >= 0) nearest.push_back(knn.sqdist[size_t(i * knn.k)]);
    }
    Graph out;
    out.spacing =
        std::max(g.voxel_size, static_cast<float>(core::MedianDistance(std::move(nearest))));
    const float max_len = std::max(o.link_voxels * g.voxel_size, 1.5f * out.spacing);
    const float max_sq = max_len * max_len;
    std::vector<std::vector<Edge>> per(static_cast<size_t>(n));
    tbb::parallel_for(int64_t{0}, n, [&](int64_t i) {
        auto& mine = per[size_t(i)];
        for (int j = 0; j < knn.k; ++j) {
            const int32_t b = knn.index[size_t(i * knn.k + j)];
            if (b < 0 || knn.sqdist[size_t(i * knn.k + j)] > max_sq) continue;
            if (b < i) {  // kept by b's list when i is in it
                bool mutual = false;
                for (int m = 0; m < knn.k; ++m) mutual |= knn.index[size_t(b) * knn.k + m] == i;
                if (mutual) continue;
            }
            const float na = normals.row(i).norm(), nb = normals.row(b).norm();
            float w = 1.0f;
            if (na > 0.0f && nb > 0.0f)
                w = 1.0f - std::abs(normals.row(i).dot(normals.row(b))) / (na * nb);
            mine.push_back({std::max(0.0f, w), int32_t(std::min<int64_t>(i, b)),
                            int32_t(std::max<int64_t>(i, b))});
        }
    });
    for (auto& e : per) out.edges.insert(out.edges.end(), e.begin(), e.end());
    tbb::parallel_sort(out.edges.begin(), out.edges.end());
    return out;
}

// Ids 0.. of the sets, numbered by their first member.
std::vector<int32_t> Compact(DisjointSets* sets, int64_t n, int32_t* count) {
    std::vector<int32_t> id(static_cast<size_t>(n), -1), out(static_cast<size_t>(n));
    int32_t next = 0;
    for (int64_t i = 0; i < n; ++i) {
        const int32_t r = sets->Find(int32_t(i));
        if (id[size_t(r)] < 0) id[size_t(r)] = next++;
        out[size_t(i)] = id[size_t(r)];
    }
    *count = next;
    return out;
}

std::vector<int32_t> Felzenszwalb(const std::vector<Edge>& edges, int64_t n,
                                  const ContextOptions& o, int32_t* count) {
    DisjointSets sets(n);
    std::vector<float> internal(size_t(n), 0.0f);
    for (const Edge& e : edges) {
        const int32_t a = sets.Find(e.a), b = sets.Find(e.b);
        if (a == b) continue;
        const float ta = internal[size_t(a)] + o.threshold / float(sets.Size(a));
        const float tb = internal[size_t(b)] + o.threshold / float(sets.Size(b));
        if (e.w <= std::min(ta, tb)) internal[size_t(sets.Join(a, b))] = e.w;
    }
    for (const Edge& e : edges) {
        const int32_t a = sets.Find(e.a), b = sets.Find(e.b);
        if (a != b && (sets.Size(a) < o.min_patch_voxels || sets.Size(b) < o.min_patch_voxels))
            sets.Join(a, b);
    }
    return Compact(&sets, n, count);
}

struct Stats {
    double n = 0.0, horizontal = 0.0, abs_nz = 0.0;
    Eigen::Vector3d s = Eigen::Vector3d::Zero();
    Eigen::Matrix3d ss = Eigen::Matrix3d::Zero();
    double zmin = 1e30, zmax = -1e30;
    void Add(const Eigen::Vector3d& p, double nz) {
        n += 1.0;
        s += p;
        ss += p * p.transpose();
        abs_nz += nz;
        horizontal += nz > 0.8 ? 1.0 : 0.0;
        zmin = std::min(zmin, p.z());
        zmax = std::max(zmax, p.z());
    }
};

struct Summary {
    float log_area, abs_nz, zmin, zmax, major, minor, scatter, horizontal;
};

// Statistics of every set (positions relative to `origin`, heights above z_floor).
std::vector<Summary> Summarise(const VoxelGrid& g, const core::Points3f& normals,
                               const std::vector<int32_t>& id, int32_t count,
                               const Eigen::Vector3d& origin, float z_floor, float spacing) {
    std::vector<Stats> st(static_cast<size_t>(count));
    for (int64_t v = 0; v < g.NumVoxels(); ++v) {
        if (id[size_t(v)] < 0) continue;
        const Eigen::Vector3d p = g.centroids.row(v).transpose().cast<double>() - origin;
        const float len = normals.row(v).norm();
        st[size_t(id[size_t(v)])].Add(p, len > 0.0f ? std::abs(normals(v, 2)) / len : 0.0);
    }
    const double cell_area = double(spacing) * double(spacing);  // the surface a voxel stands for
    std::vector<Summary> out(static_cast<size_t>(count));
    tbb::parallel_for(int32_t{0}, count, [&](int32_t c) {
        const Stats& m = st[size_t(c)];
        const Eigen::Vector3d mu = m.s / m.n;
        const Eigen::Matrix3d cov = m.ss / m.n - mu * mu.transpose();
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> xy;
        xy.computeDirect(cov.topLeftCorner<2, 2>(), Eigen::EigenvaluesOnly);
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> full;
        full.computeDirect(cov, Eigen::EigenvaluesOnly);
        const double l1 = std::max(0.0, full.eigenvalues()(2));
        const double l3 = std::max(0.0, full.eigenvalues()(0));
        const double zf = double(z_floor) - origin.z();
        Summary s{};
        s.log_area = float(std::log(m.n * cell_area));
        s.abs_nz = float(m.abs_nz / m.n);
        s.zmin = float(m.zmin - zf);
        s.zmax = float(m.zmax - zf);
        // The width of a uniform spread of variance l is sqrt(12 l).
        s.major = float(std::sqrt(12.0 * std::max(0.0, xy.eigenvalues()(1))));
        s.minor = float(std::sqrt(12.0 * std::max(0.0, xy.eigenvalues()(0))));
        s.scatter = l1 > 1e-18 ? float(l3 / l1) : 1.0f;
        s.horizontal = float(m.horizontal / m.n);
        out[size_t(c)] = s;
    });
    return out;
}

// Whether a vertical patch (its voxels `members`, ascending) has nothing behind it: on the emptier
// side of its plane (through its centroid, normal the minor horizontal axis of its voxels), within
// its span along the major axis, at most max(10, 2% of its voxel count) of the grid's voxels lie
// beyond `clearance`.
bool NothingBehind(const VoxelGrid& g, std::span<const int32_t> members, float clearance) {
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    Eigen::Matrix2d ss = Eigen::Matrix2d::Zero();
    const auto n = static_cast<double>(members.size());
    for (const int32_t v : members) {
        const Eigen::Vector2d p(g.centroids(v, 0), g.centroids(v, 1));
        mean += p;
        ss += p * p.transpose();
    }
    mean /= n;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es;
    es.computeDirect(ss / n - mean * mean.transpose());
    const Eigen::Vector2d normal = es.eigenvectors().col(0), tangent = es.eigenvectors().col(1);
    double lo = 1e30, hi = -1e30;
    for (const int32_t v : members) {
        const double t =
            (Eigen::Vector2d(g.centroids(v, 0), g.centroids(v, 1)) - mean).dot(tangent);
        lo = std::min(lo, t);
        hi = std::max(hi, t);
    }
    int64_t front = 0, back = 0;
    for (int64_t v = 0; v < g.NumVoxels(); ++v) {
        const Eigen::Vector2d d = Eigen::Vector2d(g.centroids(v, 0), g.centroids(v, 1)) - mean;
        const double t = d.dot(tangent);
        if (t < lo || t > hi) continue;
        const double off = d.dot(normal);
        front += off > clearance ? 1 : 0;
        back += off < -clearance ? 1 : 0;
    }
    return double(std::min(front, back)) <= std::max(10.0, 0.02 * n);
}

}  // namespace

void ContextOptions::Validate() const {
    if (k < 2) throw core::ConfigError("context k must be >= 2");
    if (!(threshold > 0.0f)) throw core::ConfigError("context threshold must be > 0");
    if (min_patch_voxels < 1) throw core::ConfigError("context min_patch_voxels must be >= 1");
    if (!(link_voxels > 1.0f)) throw core::ConfigError("context link_voxels must be > 1");
    if (!(structure_extent > 0.0f)) throw core::ConfigError("context structure_extent must be > 0");
    if (!(wall_height > 0.0f)) throw core::ConfigError("context wall_height must be > 0");
    if (!(wall_rise >= 0.0f)) throw core::ConfigError("context wall_rise must be >= 0");
    if (!(wall_clearance > 0.0f)) throw core::ConfigError("context wall_clearance must be > 0");
    if (!(max_wall_distance > 0.0f))
        throw core::ConfigError("context max_wall_distance must be > 0");
}

std::vector<int32_t> SegmentPatches(const VoxelGrid& grid, const core::Points3f& normals,
                                    const ContextOptions& options) {
    options.Validate();
    if (normals.rows() != grid.NumVoxels())
        throw core::Error("SegmentPatches: one normal per voxel is required");
    int32_t count = 0;
    return Felzenszwalb(GraphEdges(grid, normals, options, nullptr).edges, grid.NumVoxels(),
                        options, &count);
}

core::MatrixXfR ComputeContextFeatures(const VoxelGrid& grid, const core::Points3f& normals,
                                       float z_floor, float z_top, const ContextOptions& options,
                                       const core::KdTree* centroid_tree) {
    options.Validate();
    const int64_t n = grid.NumVoxels();
    if (normals.rows() != n)
        throw core::Error("ComputeContextFeatures: one normal per voxel is required");
    core::MatrixXfR out(n, kContextFeatures);
    if (n < 2) {
        out.setZero();
        return out;
    }
    const Eigen::Vector3d origin = grid.centroids.colwise().minCoeff().transpose().cast<double>();
    const Graph graph = GraphEdges(grid, normals, options, centroid_tree);
    const std::vector<Edge>& edges = graph.edges;
    int32_t num_patches = 0;
    const std::vector<int32_t> patch = Felzenszwalb(edges, n, options, &num_patches);
    const std::vector<Summary> ps =
        Summarise(grid, normals, patch, num_patches, origin, z_floor, graph.spacing);
    // Structure: 1 wall, 2 floor or ceiling, 0 neither.
    const float top = z_top - z_floor;
    // Each patch's voxels, ascending (a counting sort): the wall test reads them, not the grid.
    std::vector<int32_t> first(size_t(num_patches) + 1, 0), members(static_cast<size_t>(n));
    for (int64_t v = 0; v < n; ++v) ++first[size_t(patch[size_t(v)]) + 1];
    std::partial_sum(first.begin(), first.end(), first.begin());
    {
        std::vector<int32_t> next(first.begin(), first.end() - 1);
        for (int64_t v = 0; v < n; ++v)
            members[size_t(next[size_t(patch[size_t(v)])]++)] = int32_t(v);
    }
    std::vector<int8_t> kind(size_t(num_patches), 0);
    for (int32_t c = 0; c < num_patches; ++c) {
        const Summary& s = ps[size_t(c)];
        if (s.major < options.structure_extent) continue;
        if (s.abs_nz < 0.3f && s.zmax - s.zmin >= options.wall_rise &&
            NothingBehind(
                grid,
                std::span<const int32_t>(members).subspan(
                    size_t(first[size_t(c)]), size_t(first[size_t(c) + 1] - first[size_t(c)])),
                options.wall_clearance))
            kind[size_t(c)] = 1;
        const bool flat = s.abs_nz > 0.9f;
        if (flat && s.zmax < 0.15f) kind[size_t(c)] = 2;
        if (flat && s.zmin > top - 0.15f && s.zmin > options.wall_height) kind[size_t(c)] = 2;
    }
    // Objects: the rest, joined along the graph's edges.
    DisjointSets sets(n);
    for (const Edge& e : edges) {
        if (kind[size_t(patch[size_t(e.a)])] != 0 || kind[size_t(patch[size_t(e.b)])] != 0)
            continue;
        const int32_t a = sets.Find(e.a), b = sets.Find(e.b);
        if (a != b) sets.Join(a, b);
    }
    int32_t num_objects = 0;
    std::vector<int32_t> object = Compact(&sets, n, &num_objects);
    for (int64_t v = 0; v < n; ++v) {
        if (kind[size_t(patch[size_t(v)])] != 0) object[size_t(v)] = -1;
    }
    const std::vector<Summary> os =
        Summarise(grid, normals, object, num_objects, origin, z_floor, graph.spacing);
    // Horizontal distance to the nearest wall voxel.
    std::vector<float> wall_xy;
    for (int64_t v = 0; v < n; ++v) {
        if (kind[size_t(patch[size_t(v)])] != 1) continue;
        wall_xy.push_back(grid.centroids(v, 0));
        wall_xy.push_back(grid.centroids(v, 1));
    }
    const int64_t num_wall = int64_t(wall_xy.size() / 2);
    std::unique_ptr<core::KdTree> walls;
    if (num_wall > 0) walls = std::make_unique<core::KdTree>(wall_xy.data(), num_wall, 2);
    const float zf = z_floor;
    tbb::parallel_for(int64_t{0}, n, [&](int64_t v) {
        const Summary& p = ps[size_t(patch[size_t(v)])];
        const int8_t k = kind[size_t(patch[size_t(v)])];
        const Summary& o = object[size_t(v)] >= 0 ? os[size_t(object[size_t(v)])] : p;
        auto row = out.row(v);
        row << p.log_area, p.abs_nz, p.zmin, p.zmax, p.major, p.minor, p.scatter,
            k == 1 ? 1.0f : 0.0f, k == 2 ? 1.0f : 0.0f, o.log_area, o.zmin, o.zmax, o.major,
            o.minor, o.horizontal,
            (grid.centroids(v, 2) - zf - o.zmin) / std::max(0.05f, o.zmax - o.zmin), 0.0f;
        float d = options.max_wall_distance;
        if (walls) {
            int32_t idx = -1;
            float sq = 0.0f;
            const float q[2] = {grid.centroids(v, 0), grid.centroids(v, 1)};
            if (walls->Knn(q, 1, &idx, &sq) == 1) d = std::min(d, std::sqrt(sq));
        }
        row(kContextFeatures - 1) = d;
    });
    return out;
}

}  // namespace utto::models

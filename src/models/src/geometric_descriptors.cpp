#include "utto/models/geometric_descriptors.hpp"

#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <utility>

#include "utto/core/error.hpp"
#include "utto/core/knn.hpp"
#include "utto/core/normals.hpp"

namespace utto::models {
namespace {

// Moments of the points of one cell (positions relative to the grid's origin).
struct Moments {
    double n = 0.0;
    Eigen::Vector3d s = Eigen::Vector3d::Zero();
    Eigen::Matrix3d ss = Eigen::Matrix3d::Zero();
    double abs_nz = 0.0;
    double zmin = 1e30;
    double zmax = -1e30;
    void Add(const Moments& o) {
        n += o.n;
        s += o.s;
        ss += o.ss;
        abs_nz += o.abs_nz;
        zmin = std::min(zmin, o.zmin);
        zmax = std::max(zmax, o.zmax);
    }
};

float Percentile(std::vector<float> z, float q) {
    const size_t k = std::min(z.size() - 1, static_cast<size_t>(q * float(z.size() - 1)));
    std::nth_element(z.begin(), z.begin() + static_cast<std::ptrdiff_t>(k), z.end());
    return z[k];
}

// Fills the kFeaturesPerScale columns starting at `col` for scale radius r.
void ScaleFeatures(const VoxelGrid& g, const core::Points3f& normals, const Eigen::Vector3d& origin,
                   float r, int col, core::MatrixXfR* out) {
    const int64_t nv = g.NumVoxels();
    const double cell = 2.0 * double(r) / 3.0;
    std::vector<std::pair<uint64_t, int32_t>> keys(static_cast<size_t>(nv));
    std::vector<Eigen::Vector3i> cells(static_cast<size_t>(nv));
    tbb::parallel_for(int64_t{0}, nv, [&](int64_t v) {
        const Eigen::Vector3d p = g.centroids.row(v).transpose().cast<double>() - origin;
        const Eigen::Vector3i c = (p / cell).array().floor().cast<int>();
        cells[size_t(v)] = c;
        keys[size_t(v)] = {PackCell(c.x(), c.y(), c.z()), static_cast<int32_t>(v)};
    });
    tbb::parallel_sort(keys.begin(), keys.end());
    std::vector<int64_t> starts;
    for (int64_t i = 0; i < nv; ++i) {
        if (i == 0 || keys[size_t(i)].first != keys[size_t(i - 1)].first) starts.push_back(i);
    }
    const int64_t nc = static_cast<int64_t>(starts.size());
    starts.push_back(nv);
    std::vector<Moments> own(static_cast<size_t>(nc));
    std::vector<int32_t> voxel_cell(static_cast<size_t>(nv));
    std::vector<uint64_t> cell_key(static_cast<size_t>(nc));  // ascending: a sorted index
    for (int64_t c = 0; c < nc; ++c) cell_key[size_t(c)] = keys[size_t(starts[size_t(c)])].first;
    tbb::parallel_for(int64_t{0}, nc, [&](int64_t c) {
        Moments m;
        for (int64_t k = starts[size_t(c)]; k < starts[size_t(c + 1)]; ++k) {
            const int32_t v = keys[size_t(k)].second;
            voxel_cell[size_t(v)] = static_cast<int32_t>(c);
            const Eigen::Vector3d p = g.centroids.row(v).transpose().cast<double>() - origin;
            m.n += 1.0;
            m.s += p;
            m.ss += p * p.transpose();
            m.abs_nz += std::abs(double(normals(v, 2)));
            m.zmin = std::min(m.zmin, p.z());
            m.zmax = std::max(m.zmax, p.z());
        }
        own[size_t(c)] = m;
    });
    std::vector<Moments> hood(static_cast<size_t>(nc));
    tbb::parallel_for(int64_t{0}, nc, [&](int64_t c) {
        const Eigen::Vector3i base = cells[size_t(keys[size_t(starts[size_t(c)])].second)];
        Moments m;
        for (int dx = -1; dx <= 1; ++dx) {
            for (int dy = -1; dy <= 1; ++dy) {
                // z is the key's lowest field: the three cells along z are consecutive keys, found
                // with one search (and added in the same dx, dy, dz order as ever).
                const uint64_t first = PackCell(base.x() + dx, base.y() + dy, base.z() - 1);
                auto it = std::lower_bound(cell_key.begin(), cell_key.end(), first);
                for (; it != cell_key.end() && *it < first + 3; ++it)
                    m.Add(own[size_t(it - cell_key.begin())]);
            }
        }
        hood[size_t(c)] = m;
    });
    std::vector<float> counts(static_cast<size_t>(nc));
    for (int64_t c = 0; c < nc; ++c) counts[size_t(c)] = float(hood[size_t(c)].n);
    const double median = std::max(1.0f, Percentile(counts, 0.5f));
    // Per-cell features first (shared by the cell's voxels), then the voxel-relative ones.
    std::vector<Eigen::Matrix<float, 7, 1>> cf(static_cast<size_t>(nc));
    std::vector<Eigen::Vector3d> mean(static_cast<size_t>(nc));
    tbb::parallel_for(int64_t{0}, nc, [&](int64_t c) {
        const Moments& m = hood[size_t(c)];
        const Eigen::Vector3d mu = m.s / m.n;
        Eigen::Matrix3d cov = m.ss / m.n - mu * mu.transpose();
        const Eigen::Vector4f e = EigenFeatures(cov);
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
        es.computeDirect(cov, Eigen::EigenvaluesOnly);
        const double l1 = std::max(0.0, es.eigenvalues()(2));
        Eigen::Matrix<float, 7, 1> f;
        f << e(0), e(1), e(2), e(3), float(m.abs_nz / m.n), float(std::log(m.n / median)),
            float(std::sqrt(l1) / r);
        cf[size_t(c)] = f;
        mean[size_t(c)] = mu;
    });
    tbb::parallel_for(int64_t{0}, nv, [&](int64_t v) {
        const int32_t c = voxel_cell[size_t(v)];
        const Moments& m = hood[size_t(c)];
        const Eigen::Vector3d p = g.centroids.row(v).transpose().cast<double>() - origin;
        const Eigen::Vector3d d = mean[size_t(c)] - p;
        auto row = out->row(v);
        for (int k = 0; k < 7; ++k) row(col + k) = cf[size_t(c)](k);
        row(col + 7) = float((m.zmax - m.zmin) / r);
        row(col + 8) = float(d.z() / r);
        row(col + 9) = float(std::hypot(d.x(), d.y()) / r);
    });
}

}  // namespace

void DescriptorOptions::Validate() const {
    if (radii.empty()) throw core::ConfigError("descriptor radii: need at least one scale");
    for (float r : radii) {
        if (!(r > 0.0f)) throw core::ConfigError("descriptor radii: each must be > 0");
    }
    if (!(floor_percentile >= 0.0f && floor_percentile < 0.5f))
        throw core::ConfigError("floor_percentile must be in [0, 0.5)");
    if (!(top_percentile > 0.5f && top_percentile <= 1.0f))
        throw core::ConfigError("top_percentile must be in (0.5, 1]");
    if (normal_k < 3) throw core::ConfigError("normal_k must be >= 3");
    if (context) context_options.Validate();
}

int DescriptorDim(const DescriptorOptions& options) {
    return static_cast<int>(options.radii.size()) * kFeaturesPerScale + kGlobalFeatures +
           (options.context ? kContextFeatures : 0);
}

Eigen::Vector4f EigenFeatures(const Eigen::Matrix3d& covariance) {
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
    es.computeDirect(covariance);
    const double l3 = std::max(0.0, es.eigenvalues()(0));
    const double l2 = std::max(0.0, es.eigenvalues()(1));
    const double l1 = std::max(0.0, es.eigenvalues()(2));
    if (!(l1 > 1e-18)) return {0.0f, 0.0f, 1.0f, 0.0f};
    const double nz = std::abs(es.eigenvectors().col(0).z());
    return {float((l1 - l2) / l1), float((l2 - l3) / l1), float(l3 / l1), float(nz)};
}

core::MatrixXfR ComputeDescriptors(const VoxelGrid& grid, const DescriptorOptions& options) {
    options.Validate();
    const int64_t nv = grid.NumVoxels();
    if (nv == 0) throw core::Error("ComputeDescriptors: the grid has no voxels");
    core::MatrixXfR out(nv, DescriptorDim(options));
    std::vector<float> z(static_cast<size_t>(nv));
    for (int64_t v = 0; v < nv; ++v) z[size_t(v)] = grid.centroids(v, 2);
    const float zf = Percentile(z, options.floor_percentile);
    const float zt = Percentile(z, options.top_percentile);
    const Eigen::Vector3d origin = grid.centroids.colwise().minCoeff().transpose().cast<double>();
    // One kd-tree of the centroids serves the normals' k-NN and the context graph's.
    std::unique_ptr<core::KdTree> tree;
    core::Points3f estimated;
    if (options.normals == DescriptorNormals::kEstimated) {
        tree = std::make_unique<core::KdTree>(grid.centroids.data(), nv, 3);
        // Only |n_z| is read: the PCA's arbitrary sign does not matter.
        estimated = core::PcaNormals(
            grid.centroids,
            core::KnnSelf(grid.centroids.data(), nv, 3, std::max(options.normal_k, 3), *tree));
    }
    const core::Points3f& normals =
        options.normals == DescriptorNormals::kEstimated ? estimated : grid.normals;
    for (size_t s = 0; s < options.radii.size(); ++s)
        ScaleFeatures(grid, normals, origin, options.radii[s], int(s) * kFeaturesPerScale, &out);
    const int g0 = static_cast<int>(options.radii.size()) * kFeaturesPerScale;
    const float span = std::max(0.1f, zt - zf);
    tbb::parallel_for(int64_t{0}, nv, [&](int64_t v) {
        const float zv = grid.centroids(v, 2);
        out(v, g0 + 0) = std::abs(normals(v, 2));
        out(v, g0 + 1) = zv - zf;
        out(v, g0 + 2) = zt - zv;
        out(v, g0 + 3) = (zv - zf) / span;
    });
    if (options.context)
        out.rightCols(kContextFeatures) =
            ComputeContextFeatures(grid, normals, zf, zt, options.context_options, tree.get());
    return out;
}

}  // namespace utto::models

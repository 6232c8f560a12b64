#include "utto/models/voxel_grid.hpp"

#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <cmath>
#include <string>
#include <utility>

#include "utto/core/error.hpp"

namespace utto::models {

VoxelGrid Voxelize(const core::Points3f& positions, const core::Points3f& normals,
                   float voxel_size) {
    if (!(voxel_size > 0.0f)) throw core::ConfigError("voxel_size must be > 0");
    if (normals.rows() != positions.rows())
        throw core::Error("Voxelize: positions and normals differ in rows");
    const int64_t n = positions.rows();
    constexpr double kLimit = double(int64_t{1} << 20) - 2.0;
    std::vector<std::pair<uint64_t, int32_t>> keys(static_cast<size_t>(n));
    tbb::parallel_for(int64_t{0}, n, [&](int64_t i) {
        int64_t c[3];
        for (int a = 0; a < 3; ++a) {
            const double v = std::floor(double(positions(i, a)) / double(voxel_size));
            if (!(std::abs(v) < kLimit))
                throw core::Error("Voxelize: point " + std::to_string(i) +
                                  " is outside the grid range");
            c[a] = static_cast<int64_t>(v);
        }
        keys[static_cast<size_t>(i)] = {PackCell(c[0], c[1], c[2]), static_cast<int32_t>(i)};
    });
    tbb::parallel_sort(keys.begin(), keys.end());
    std::vector<int64_t> starts;
    for (int64_t i = 0; i < n; ++i) {
        if (i == 0 || keys[size_t(i)].first != keys[size_t(i - 1)].first) starts.push_back(i);
    }
    const int64_t nv = static_cast<int64_t>(starts.size());
    starts.push_back(n);
    VoxelGrid g;
    g.voxel_size = voxel_size;
    g.centroids.resize(nv, 3);
    g.normals.resize(nv, 3);
    g.counts.assign(size_t(nv), 0);
    g.point_voxel.assign(size_t(n), 0);
    tbb::parallel_for(int64_t{0}, nv, [&](int64_t v) {
        Eigen::Vector3d p = Eigen::Vector3d::Zero();
        Eigen::Vector3d q = Eigen::Vector3d::Zero();
        for (int64_t k = starts[size_t(v)]; k < starts[size_t(v + 1)]; ++k) {
            const int32_t i = keys[size_t(k)].second;
            p += positions.row(i).transpose().cast<double>();
            q += normals.row(i).transpose().cast<double>();
            g.point_voxel[size_t(i)] = static_cast<int32_t>(v);
        }
        const int64_t cnt = starts[size_t(v + 1)] - starts[size_t(v)];
        g.counts[size_t(v)] = static_cast<int32_t>(cnt);
        g.centroids.row(v) = (p / double(cnt)).transpose().cast<float>();
        const double len = q.norm();
        g.normals.row(v) =
            len > 1e-9 ? (q / len).transpose().cast<float>() : Eigen::RowVector3f::Zero().eval();
    });
    return g;
}

}  // namespace utto::models

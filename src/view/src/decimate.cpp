#include "utto/view/decimate.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "utto/core/error.hpp"

namespace utto::view {
namespace {

/// Cell keys of every vertex for cell size `h` (21 bits per axis from the bounding box corner).
std::vector<uint64_t> CellKeys(const core::Points3f& p, const Eigen::RowVector3f& lo, double h) {
    std::vector<uint64_t> keys(static_cast<size_t>(p.rows()));
    const double inv = 1.0 / h;
    for (Eigen::Index v = 0; v < p.rows(); ++v) {
        uint64_t key = 0;
        for (int a = 0; a < 3; ++a) {
            const double c = std::floor((p(v, a) - lo(a)) * inv);
            key = (key << 21) | static_cast<uint64_t>(std::clamp(c, 0.0, 2097151.0));
        }
        keys[static_cast<size_t>(v)] = key;
    }
    return keys;
}

size_t CountDistinct(std::vector<uint64_t> keys) {
    std::sort(keys.begin(), keys.end());
    return static_cast<size_t>(std::unique(keys.begin(), keys.end()) - keys.begin());
}

}  // namespace

Decimation DecimateForPage(const core::Points3f& positions, const core::Faces3i& faces,
                           int64_t max_vertices) {
    if (max_vertices < 1)
        throw core::ConfigError("max_vertices = " + std::to_string(max_vertices) +
                                ": must be >= 1");
    const int64_t n = positions.rows();
    Decimation d;
    if (n <= max_vertices) {
        d.kept.resize(static_cast<size_t>(n));
        for (int64_t v = 0; v < n; ++v) d.kept[static_cast<size_t>(v)] = static_cast<int32_t>(v);
        d.faces = faces;
        return d;
    }
    const Eigen::RowVector3f lo = positions.colwise().minCoeff(),
                             hi = positions.colwise().maxCoeff();
    const double extent = std::max(static_cast<double>((hi - lo).maxCoeff()), 1e-9);
    // Bisection on log(h): `low` keeps too many groups, `high` few enough.
    double low = extent / 2097151.0, high = extent * 1.01;
    for (int it = 0; it < 40 && high / low > 1.002; ++it) {
        const double mid = std::sqrt(low * high);
        (CountDistinct(CellKeys(positions, lo, mid)) > static_cast<size_t>(max_vertices) ? low
                                                                                         : high) =
            mid;
    }
    d.cell = high;
    const std::vector<uint64_t> keys = CellKeys(positions, lo, high);
    std::vector<int32_t> order(static_cast<size_t>(n));
    for (int64_t v = 0; v < n; ++v) order[static_cast<size_t>(v)] = static_cast<int32_t>(v);
    std::stable_sort(order.begin(), order.end(), [&](int32_t a, int32_t b) {
        return keys[static_cast<size_t>(a)] < keys[static_cast<size_t>(b)];
    });
    // Each group keeps the member nearest its mean (the lowest index on ties).
    std::vector<int32_t> group_of(static_cast<size_t>(n));
    std::vector<int32_t> chosen;
    for (size_t a = 0; a < order.size();) {
        size_t b = a;
        Eigen::RowVector3d mean = Eigen::RowVector3d::Zero();
        while (b < order.size() &&
               keys[static_cast<size_t>(order[b])] == keys[static_cast<size_t>(order[a])]) {
            mean += positions.row(order[b]).cast<double>();
            ++b;
        }
        mean /= static_cast<double>(b - a);
        int32_t best = order[a];
        double best_d = std::numeric_limits<double>::infinity();
        for (size_t k = a; k < b; ++k) {
            const double dist = (positions.row(order[k]).cast<double>() - mean).squaredNorm();
            if (dist < best_d || (dist == best_d && order[k] < best))
                best_d = dist, best = order[k];
        }
        for (size_t k = a; k < b; ++k) group_of[static_cast<size_t>(order[k])] = best;
        chosen.push_back(best);
        a = b;
    }
    std::sort(chosen.begin(), chosen.end());
    std::vector<int32_t> page_index(static_cast<size_t>(n), -1);
    for (size_t i = 0; i < chosen.size(); ++i)
        page_index[static_cast<size_t>(chosen[i])] = static_cast<int32_t>(i);
    d.kept = std::move(chosen);

    std::vector<std::array<int32_t, 3>> tris;
    tris.reserve(static_cast<size_t>(faces.rows()));
    for (Eigen::Index f = 0; f < faces.rows(); ++f) {
        std::array<int32_t, 3> t{};
        for (int c = 0; c < 3; ++c)
            t[c] = page_index[static_cast<size_t>(group_of[static_cast<size_t>(faces(f, c))])];
        if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) continue;
        std::rotate(t.begin(), std::min_element(t.begin(), t.end()),
                    t.end());  // same winding, smallest first
        tris.push_back(t);
    }
    std::sort(tris.begin(), tris.end());
    tris.erase(std::unique(tris.begin(), tris.end()), tris.end());
    d.faces.resize(static_cast<Eigen::Index>(tris.size()), 3);
    for (size_t f = 0; f < tris.size(); ++f) {
        for (int c = 0; c < 3; ++c)
            d.faces(static_cast<Eigen::Index>(f), c) = tris[f][static_cast<size_t>(c)];
    }
    return d;
}

}  // namespace utto::view

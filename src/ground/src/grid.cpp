#include "utto/ground/grid.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "utto/core/error.hpp"

namespace utto::ground {

Eigen::Vector2i GridFrame::CellOf(double x, double y) const {
    return {static_cast<int>(std::floor((x - x0) / cell)),
            static_cast<int>(std::floor((y - y0) / cell))};
}

Eigen::Vector2d GridFrame::Center(int i, int j) const {
    return {x0 + (i + 0.5) * cell, y0 + (j + 0.5) * cell};
}

Eigen::Vector2d GridFrame::Center(int64_t index) const {
    return Center(static_cast<int>(index % width), static_cast<int>(index / width));
}

MapSamples SampleMap(const core::Scene& map, const std::vector<int32_t>& labels,
                     const std::vector<float>& confidence, double spacing) {
    const auto n = static_cast<size_t>(map.NumVertices());
    if (labels.size() != n) throw core::Error("SampleMap: one label per vertex expected");
    if (!confidence.empty() && confidence.size() != n)
        throw core::Error("SampleMap: one confidence per vertex expected");
    if (!(spacing > 0)) throw core::Error("SampleMap: spacing must be > 0");
    MapSamples s;
    s.x.reserve(n);
    auto add = [&](const Eigen::Vector3f& p, size_t v) {
        s.x.push_back(p.x());
        s.y.push_back(p.y());
        s.z.push_back(p.z());
        s.label.push_back(labels[v]);
        s.confidence.push_back(confidence.empty() ? 1.0f : confidence[v]);
    };
    for (size_t v = 0; v < n; ++v) add(map.positions.row(static_cast<Eigen::Index>(v)), v);
    // Triangles: a barycentric lattice of step <= spacing along every edge; each point takes the
    // attributes of its nearest corner (largest barycentric weight).
    for (Eigen::Index t = 0; t < map.faces.rows(); ++t) {
        const int a = map.faces(t, 0), b = map.faces(t, 1), c = map.faces(t, 2);
        const Eigen::Vector3f pa = map.positions.row(a), pb = map.positions.row(b),
                              pc = map.positions.row(c);
        const double longest = std::max({(pb - pa).norm(), (pc - pb).norm(), (pa - pc).norm()});
        const int k = static_cast<int>(std::ceil(longest / spacing));
        if (k <= 1) continue;
        const Eigen::Vector3f u = (pb - pa) / static_cast<float>(k),
                              w = (pc - pa) / static_cast<float>(k);
        for (int i = 0; i <= k; ++i) {
            for (int j = 0; i + j <= k; ++j) {
                const int l = k - i - j;
                if (i == k || j == k || l == k) continue;  // the corners are vertices
                const auto corner = static_cast<size_t>(l >= i && l >= j ? a : (i >= j ? b : c));
                add(pa + static_cast<float>(i) * u + static_cast<float>(j) * w, corner);
            }
        }
    }
    return s;
}

FloorEstimate EstimateFloor(const core::Scene& map, const GroundOptions& o) {
    FloorEstimate out;
    if (map.NumVertices() == 0) return out;
    const double zmin = map.positions.col(2).minCoeff(), zmax = map.positions.col(2).maxCoeff();
    out.z = zmin;
    const auto bins = static_cast<size_t>(std::floor((zmax - zmin) / o.floor_bin)) + 1;
    std::vector<double> weight(bins, 0.0), moment(bins, 0.0);
    auto add = [&](double z, double w) {
        const auto b = std::min(bins - 1, static_cast<size_t>((z - zmin) / o.floor_bin));
        weight[b] += w;
        moment[b] += w * z;
    };
    if (map.HasFaces()) {
        const double cos_horizontal = std::cos(10.0 * M_PI / 180.0);
        for (Eigen::Index t = 0; t < map.faces.rows(); ++t) {
            const Eigen::Vector3d a = map.positions.row(map.faces(t, 0)).cast<double>(),
                                  b = map.positions.row(map.faces(t, 1)).cast<double>(),
                                  c = map.positions.row(map.faces(t, 2)).cast<double>();
            const Eigen::Vector3d nrm = (b - a).cross(c - a);
            const double len = nrm.norm();
            if (len <= 0 || std::abs(nrm.z()) < cos_horizontal * len) continue;
            add((a.z() + b.z() + c.z()) / 3.0, 0.5 * len);
        }
    } else {
        for (Eigen::Index v = 0; v < map.positions.rows(); ++v) add(map.positions(v, 2), 1.0);
    }
    // A level is a bin with its two neighbours (a noisy floor spans three bins).
    std::vector<double> level(bins, 0.0);
    for (size_t b = 0; b < bins; ++b) {
        level[b] = weight[b] + (b > 0 ? weight[b - 1] : 0.0) + (b + 1 < bins ? weight[b + 1] : 0.0);
    }
    out.largest_weight = *std::max_element(level.begin(), level.end());
    if (out.largest_weight <= 0) return out;
    size_t b = 0;
    while (level[b] < o.floor_share * out.largest_weight) ++b;
    while (b + 1 < bins && level[b + 1] > level[b]) ++b;  // up to the level's peak
    double w = 0, m = 0;
    for (size_t k = (b > 0 ? b - 1 : 0); k <= std::min(bins - 1, b + 1); ++k) {
        w += weight[k];
        m += moment[k];
    }
    out.found = true;
    out.z = m / w;
    out.level_weight = level[b];
    return out;
}

int64_t NavigationGrid::CountFree() const {
    return std::count(free.begin(), free.end(), uint8_t{1});
}

NavigationGrid BuildNavigationGrid(const MapSamples& s, double floor_z, const GroundOptions& o) {
    o.Validate();
    if (s.Size() == 0) throw core::Error("BuildNavigationGrid: the map has no samples");
    NavigationGrid g;
    g.floor_z = floor_z;
    const auto [xmin, xmax] = std::minmax_element(s.x.begin(), s.x.end());
    const auto [ymin, ymax] = std::minmax_element(s.y.begin(), s.y.end());
    const int pad = static_cast<int>(std::ceil(o.robot_radius / o.cell)) + 2;
    GridFrame& f = g.frame;
    f.cell = o.cell;
    f.x0 = (std::floor(*xmin / o.cell) - pad) * o.cell;
    f.y0 = (std::floor(*ymin / o.cell) - pad) * o.cell;
    const double w = std::floor((*xmax - f.x0) / o.cell) + 1 + pad;
    const double h = std::floor((*ymax - f.y0) / o.cell) + 1 + pad;
    if (w * h > 4e8) {
        throw core::ConfigError("ground.cell = " + std::to_string(o.cell) + ": the map's " +
                                std::to_string(*xmax - *xmin) + " x " +
                                std::to_string(*ymax - *ymin) + " m need over 4e8 cells");
    }
    f.width = static_cast<int>(w);
    f.height = static_cast<int>(h);
    const auto cells = static_cast<size_t>(f.Size());
    g.floor.assign(cells, 0);
    g.occupied.assign(cells, 0);
    g.observed.assign(cells, 0);
    g.sample_cell.resize(s.Size());
    const double inv = 1.0 / o.cell;
    for (size_t k = 0; k < s.Size(); ++k) {
        const auto i = static_cast<int>((s.x[k] - f.x0) * inv);
        const auto j = static_cast<int>((s.y[k] - f.y0) * inv);
        const auto c = static_cast<int32_t>(static_cast<int64_t>(j) * f.width + i);
        g.sample_cell[k] = c;
        const double dz = s.z[k] - floor_z;
        g.observed[static_cast<size_t>(c)] = 1;
        if (std::abs(dz) <= o.floor_tolerance) g.floor[static_cast<size_t>(c)] = 1;
        if (dz > o.floor_clearance && dz <= o.robot_height) g.occupied[static_cast<size_t>(c)] = 1;
    }
    g.traversable.resize(cells);
    for (size_t c = 0; c < cells; ++c) g.traversable[c] = g.floor[c] && !g.occupied[c];
    // Erosion by the cells whose square comes within robot_radius of the centre cell's centre.
    const int r = static_cast<int>(std::ceil(o.robot_radius / o.cell + 0.5));
    cv::Mat kernel(2 * r + 1, 2 * r + 1, CV_8U, cv::Scalar(0));
    for (int dy = -r; dy <= r; ++dy) {
        for (int dx = -r; dx <= r; ++dx) {
            const double ex = std::max(0.0, std::abs(dx) - 0.5),
                         ey = std::max(0.0, std::abs(dy) - 0.5);
            if (std::hypot(ex, ey) * o.cell <= o.robot_radius)
                kernel.at<uint8_t>(dy + r, dx + r) = 1;
        }
    }
    g.free.assign(cells, 0);
    const cv::Mat in(f.height, f.width, CV_8U, g.traversable.data());
    cv::Mat out(f.height, f.width, CV_8U, g.free.data());
    cv::erode(in, out, kernel, cv::Point(r, r), 1, cv::BORDER_CONSTANT, cv::Scalar(0));
    return g;
}

}  // namespace utto::ground

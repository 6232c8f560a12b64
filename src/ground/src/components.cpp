#include "utto/ground/components.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace utto::ground {

ClassMaskResult ExtractClassComponents(const MapSamples& s, const NavigationGrid& g, int32_t label,
                                       const GroundOptions& o) {
    const GridFrame& f = g.frame;
    const auto cells = static_cast<size_t>(f.Size());
    ClassMaskResult r;
    r.raw.assign(cells, 0);
    // Each sample marks the cells that a cell-sized square centred on it overlaps.
    const double half = 0.5 * f.cell, inv = 1.0 / f.cell;
    for (size_t k = 0; k < s.Size(); ++k) {
        if (s.label[k] != label) continue;
        ++r.class_samples;
        if (s.confidence[k] < o.min_confidence) continue;
        ++r.confident_samples;
        const int i0 = std::max(0, static_cast<int>(std::floor((s.x[k] - half - f.x0) * inv)));
        const int i1 =
            std::min(f.width - 1, static_cast<int>(std::floor((s.x[k] + half - f.x0) * inv)));
        const int j0 = std::max(0, static_cast<int>(std::floor((s.y[k] - half - f.y0) * inv)));
        const int j1 =
            std::min(f.height - 1, static_cast<int>(std::floor((s.y[k] + half - f.y0) * inv)));
        for (int j = j0; j <= j1; ++j)
            for (int i = i0; i <= i1; ++i) r.raw[static_cast<size_t>(f.Index(i, j))] = 1;
    }
    r.cleaned = r.raw;
    cv::Mat mask(f.height, f.width, CV_8U, r.cleaned.data());
    if (o.open_cells > 0) {
        const int n = 2 * o.open_cells + 1;
        cv::Mat along_x, along_y;
        cv::morphologyEx(mask, along_x, cv::MORPH_OPEN, cv::Mat::ones(1, n, CV_8U),
                         cv::Point(-1, -1), 1, cv::BORDER_CONSTANT, cv::Scalar(0));
        cv::morphologyEx(mask, along_y, cv::MORPH_OPEN, cv::Mat::ones(n, 1, CV_8U),
                         cv::Point(-1, -1), 1, cv::BORDER_CONSTANT, cv::Scalar(0));
        cv::bitwise_or(along_x, along_y, mask);
    }
    if (o.close_cells > 0) {
        const int n = 2 * o.close_cells + 1;
        cv::morphologyEx(mask, mask, cv::MORPH_CLOSE, cv::Mat::ones(n, n, CV_8U), cv::Point(-1, -1),
                         1, cv::BORDER_CONSTANT, cv::Scalar(0));
    }
    cv::Mat labels, stats, centroids;
    const int count = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
    if (count <= 1) return r;
    std::vector<ClassComponent> comp(static_cast<size_t>(count));
    const auto* lab = labels.ptr<int32_t>(0);
    for (size_t c = 0; c < cells; ++c) {
        if (lab[c] > 0) comp[static_cast<size_t>(lab[c])].cells.push_back(static_cast<int32_t>(c));
    }
    // Per component: the class samples in its cells (confidence, heights).
    std::vector<double> conf_sum(static_cast<size_t>(count), 0.0),
        z_sum(static_cast<size_t>(count), 0.0);
    std::vector<double> z_lo(static_cast<size_t>(count), 1e300),
        z_hi(static_cast<size_t>(count), -1e300);
    for (size_t k = 0; k < s.Size(); ++k) {
        if (s.label[k] != label || s.confidence[k] < o.min_confidence) continue;
        const auto c = static_cast<size_t>(lab[g.sample_cell[k]]);
        if (c == 0) continue;
        ++comp[c].samples;
        conf_sum[c] += s.confidence[k];
        z_sum[c] += s.z[k];
        z_lo[c] = std::min(z_lo[c], static_cast<double>(s.z[k]));
        z_hi[c] = std::max(z_hi[c], static_cast<double>(s.z[k]));
    }
    const double cell_area = f.cell * f.cell;
    for (int c = 1; c < count; ++c) {
        ClassComponent& k = comp[static_cast<size_t>(c)];
        k.area_m2 = static_cast<double>(k.cells.size()) * cell_area;
        if (k.area_m2 < o.min_component_area - 1e-12) {
            ++r.dropped_small;
            continue;
        }
        Eigen::Vector2d sum = Eigen::Vector2d::Zero();
        Eigen::Vector2d lo(1e300, 1e300), hi(-1e300, -1e300);
        for (const int32_t cell : k.cells) {
            const Eigen::Vector2d p = f.Center(cell);
            sum += p;
            lo = lo.cwiseMin(p);
            hi = hi.cwiseMax(p);
        }
        const bool has = k.samples > 0;
        const auto n = static_cast<double>(k.cells.size());
        k.mean_confidence =
            has ? conf_sum[static_cast<size_t>(c)] / static_cast<double>(k.samples) : 1.0;
        k.centroid = {
            sum.x() / n, sum.y() / n,
            has ? z_sum[static_cast<size_t>(c)] / static_cast<double>(k.samples) : g.floor_z};
        k.box_min = {lo.x() - half, lo.y() - half, has ? z_lo[static_cast<size_t>(c)] : g.floor_z};
        k.box_max = {hi.x() + half, hi.y() + half, has ? z_hi[static_cast<size_t>(c)] : g.floor_z};
        k.id = static_cast<int>(r.kept.size()) + 1;
        r.kept.push_back(std::move(k));
    }
    return r;
}

}  // namespace utto::ground

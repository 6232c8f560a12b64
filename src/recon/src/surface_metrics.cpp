#include "utto/recon/surface_metrics.hpp"

#include <tbb/parallel_for.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <nanoflann.hpp>
#include <numeric>
#include <random>

#include "utto/core/error.hpp"

namespace utto::recon {
namespace {

struct CloudAdaptor {
    const core::Points3f& pts;
    [[nodiscard]] size_t kdtree_get_point_count() const { return static_cast<size_t>(pts.rows()); }
    [[nodiscard]] float kdtree_get_pt(size_t i, size_t d) const {
        return pts(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(d));
    }
    template <class B>
    bool kdtree_get_bbox(B&) const {
        return false;
    }
};

using KdTree =
    nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, CloudAdaptor>,
                                        CloudAdaptor, 3>;

double Median(std::vector<double> v) {
    if (v.empty()) return 0;
    const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
    std::nth_element(v.begin(), mid, v.end());
    return *mid;
}

double Mean(const std::vector<double>& v) {
    return v.empty() ? 0.0
                     : std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

}  // namespace

void SurfaceMetricsConfig::Validate() const {
    if (!(sample_spacing > 0)) throw core::ConfigError("metrics.sample_spacing: must be > 0");
    if (max_samples < 1) throw core::ConfigError("metrics.max_samples: must be >= 1");
    for (double t : thresholds)
        if (!(t > 0)) throw core::ConfigError("metrics.thresholds: every threshold must be > 0");
}

core::Points3f SampleSurface(const core::Scene& mesh, double spacing, int64_t max_samples,
                             uint64_t seed) {
    if (!mesh.HasFaces()) return mesh.positions;
    const Eigen::Index nf = mesh.faces.rows();
    std::vector<double> cdf(static_cast<size_t>(nf));
    double total = 0;
    for (Eigen::Index f = 0; f < nf; ++f) {
        const Eigen::Vector3f a = mesh.positions.row(mesh.faces(f, 0)),
                              b = mesh.positions.row(mesh.faces(f, 1)),
                              c = mesh.positions.row(mesh.faces(f, 2));
        total += 0.5 * static_cast<double>((b - a).cross(c - a).norm());
        cdf[static_cast<size_t>(f)] = total;
    }
    const auto n =
        std::clamp<int64_t>(static_cast<int64_t>(total / (spacing * spacing)), 1, max_samples);
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> uni(0.0, 1.0);
    core::Points3f out(n, 3);
    for (int64_t s = 0; s < n; ++s) {
        const double r = uni(rng) * total;
        const auto f = static_cast<Eigen::Index>(std::min<size_t>(
            static_cast<size_t>(std::lower_bound(cdf.begin(), cdf.end(), r) - cdf.begin()),
            cdf.size() - 1));
        double u = uni(rng), v = uni(rng);
        if (u + v > 1) {
            u = 1 - u;
            v = 1 - v;
        }
        const Eigen::Vector3f a = mesh.positions.row(mesh.faces(f, 0)),
                              b = mesh.positions.row(mesh.faces(f, 1)),
                              c = mesh.positions.row(mesh.faces(f, 2));
        out.row(s) =
            (a + static_cast<float>(u) * (b - a) + static_cast<float>(v) * (c - a)).transpose();
    }
    return out;
}

std::vector<double> NearestDistances(const core::Points3f& query, const core::Points3f& target) {
    if (target.rows() == 0) return std::vector<double>(static_cast<size_t>(query.rows()), 1e9);
    CloudAdaptor adaptor{target};
    KdTree tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(10));
    tree.buildIndex();
    std::vector<double> d(static_cast<size_t>(query.rows()));
    tbb::parallel_for(Eigen::Index{0}, query.rows(), [&](Eigen::Index i) {
        const float q[3] = {query(i, 0), query(i, 1), query(i, 2)};
        uint32_t idx = 0;
        float d2 = 0;
        tree.knnSearch(q, 1, &idx, &d2);
        d[static_cast<size_t>(i)] = std::sqrt(static_cast<double>(d2));
    });
    return d;
}

SurfaceMetrics CompareSurfaces(const core::Scene& estimate, const core::Scene& reference,
                               const SurfaceMetricsConfig& config) {
    config.Validate();
    const core::Points3f est =
        SampleSurface(estimate, config.sample_spacing, config.max_samples, config.seed);
    const core::Points3f ref =
        SampleSurface(reference, config.sample_spacing, config.max_samples, config.seed + 1);
    const std::vector<double> acc = NearestDistances(est, ref);
    const std::vector<double> comp = NearestDistances(ref, est);
    SurfaceMetrics m;
    m.samples_estimate = est.rows();
    m.samples_reference = ref.rows();
    m.accuracy_mean = Mean(acc);
    m.accuracy_median = Median(acc);
    m.completeness_mean = Mean(comp);
    m.completeness_median = Median(comp);
    for (double t : config.thresholds) {
        ThresholdScores s;
        s.threshold = t;
        const auto below = [t](const std::vector<double>& v) {
            return v.empty() ? 0.0
                             : static_cast<double>(std::count_if(v.begin(), v.end(),
                                                                 [t](double x) { return x < t; })) /
                                   static_cast<double>(v.size());
        };
        s.precision = below(acc);
        s.recall = below(comp);
        s.fscore = s.precision + s.recall > 0
                       ? 2 * s.precision * s.recall / (s.precision + s.recall)
                       : 0.0;
        m.scores.push_back(s);
    }
    return m;
}

}  // namespace utto::recon

#include "utto/eval/transfer.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <nanoflann.hpp>
#include <span>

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

/// The match rule, shared by the grid and the tree: the smallest squared distance within the
/// (inclusive) cap, and among equal distances the smallest source index.
struct Nearest {
    float dist2;
    uint32_t index = UINT32_MAX;
    [[nodiscard]] bool found() const { return index != UINT32_MAX; }
    void Offer(float d2, uint32_t i) {
        if (d2 < dist2 || (d2 == dist2 && i < index)) dist2 = d2, index = i;
    }
};

/// nanoflann result set applying Nearest's rule. nanoflann presents only points strictly nearer
/// than worstDist(), so it reports the next float above the best distance: ties and a point at
/// exactly the cap are offered too.
class NearestResult {
  public:
    NearestResult(float bound, std::span<const uint32_t> original) : original_(original) {
        best_.dist2 = bound;
    }
    [[nodiscard]] size_t size() const { return best_.found() ? 1 : 0; }
    [[nodiscard]] bool full() const { return true; }
    bool addPoint(float dist2, uint32_t sorted_index) {
        best_.Offer(dist2, original_[sorted_index]);
        return true;
    }
    [[nodiscard]] float worstDist() const {
        return std::nextafter(best_.dist2, std::numeric_limits<float>::infinity());
    }
    [[nodiscard]] const Nearest& best() const { return best_; }

  private:
    Nearest best_;
    std::span<const uint32_t> original_;
};

constexpr int64_t kMaxCells = int64_t{1} << 25;  // the dense cell table: at most 128 MiB

/// The source points bucketed into a dense grid of cubic cells, one empty cell of padding on every
/// side (so a query just outside the source's box still has a cell), the points of cell c stored
/// (coordinates split per axis, with their source index) at [start[c], start[c + 1]).
struct SourceGrid {
    double cell = 0.0;
    std::array<double, 3> origin{};  ///< the lower corner of padded cell (1, 1, 1)
    std::array<int64_t, 3> dims{};   ///< padded cells per axis
    std::vector<uint32_t> start;
    std::vector<float> x, y, z;
    std::vector<uint32_t> index;

    /// The padded cell of a point, or -1 when it lies outside the padded grid.
    [[nodiscard]] int64_t CellOf(const float* p) const {
        int64_t id = 0;
        for (int a = 2; a >= 0; --a) {
            const double u =
                std::floor((static_cast<double>(p[a]) - origin[static_cast<size_t>(a)]) / cell) +
                1.0;
            if (!(u >= 0.0) || u >= static_cast<double>(dims[static_cast<size_t>(a)])) return -1;
            id = id * dims[static_cast<size_t>(a)] + static_cast<int64_t>(u);
        }
        return id;
    }
};

/// Counting sort of `n` cell ids (-1 = none) into `start` (cells + 1 offsets) and `order`.
void BucketByCell(const std::vector<int64_t>& cell_of, int64_t cells, std::vector<uint32_t>* start,
                  std::vector<uint32_t>* order) {
    start->assign(static_cast<size_t>(cells) + 1, 0);
    for (const int64_t c : cell_of) {
        if (c >= 0) ++(*start)[static_cast<size_t>(c) + 1];
    }
    for (size_t c = 1; c < start->size(); ++c) (*start)[c] += (*start)[c - 1];
    order->resize(start->back());
    std::vector<uint32_t> fill(start->begin(), start->end() - 1);
    for (size_t i = 0; i < cell_of.size(); ++i) {
        const int64_t c = cell_of[i];
        if (c >= 0) (*order)[fill[static_cast<size_t>(c)]++] = static_cast<uint32_t>(i);
    }
}

/// The grid for `source`, or false when the points do not suit one (non-finite or no extent).
/// Cells are at least the cap wide, so a query's 3 x 3 x 3 block of cells holds every point
/// within the cap; without a cap about one point per cell (from the box's volume).
bool BuildSourceGrid(const core::Points3f& source, double cap, SourceGrid* g) {
    const Eigen::Vector3f lo = source.colwise().minCoeff(), hi = source.colwise().maxCoeff();
    if (!lo.allFinite() || !hi.allFinite()) return false;
    const Eigen::Vector3d ext = (hi - lo).cast<double>();
    const double widest = ext.maxCoeff();
    if (!(widest > 0.0)) return false;
    // The volume of the box, flat axes counted as 1% of the widest (a planar scan).
    const double volume = std::max(ext.x(), 0.01 * widest) * std::max(ext.y(), 0.01 * widest) *
                          std::max(ext.z(), 0.01 * widest);
    const double n = static_cast<double>(source.rows());
    g->cell = std::max(
        {cap, std::cbrt(volume / n), std::cbrt(volume / static_cast<double>(kMaxCells / 2))});
    int64_t cells = 1;
    for (int a = 0; a < 3; ++a) {
        // the grid rounds outward, so that every point falls inside it
        g->dims[static_cast<size_t>(a)] = static_cast<int64_t>(ext[a] / g->cell) + 3;
        g->origin[static_cast<size_t>(a)] = static_cast<double>(lo[a]);
        cells *= g->dims[static_cast<size_t>(a)];
    }
    if (cells > kMaxCells) return false;
    std::vector<int64_t> cell_of(static_cast<size_t>(source.rows()));
    tbb::parallel_for(tbb::blocked_range<size_t>(0, cell_of.size(), 8192),
                      [&](const tbb::blocked_range<size_t>& r) {
                          for (size_t i = r.begin(); i != r.end(); ++i)
                              cell_of[i] =
                                  g->CellOf(source.row(static_cast<Eigen::Index>(i)).data());
                      });
    BucketByCell(cell_of, cells, &g->start, &g->index);
    if (g->index.size() != cell_of.size()) return false;  // a point fell outside (cannot happen)
    g->x.resize(g->index.size());
    g->y.resize(g->index.size());
    g->z.resize(g->index.size());
    tbb::parallel_for(tbb::blocked_range<size_t>(0, g->index.size(), 8192),
                      [&](const tbb::blocked_range<size_t>& r) {
                          for (size_t s = r.begin(); s != r.end(); ++s) {
                              const auto row = static_cast<Eigen::Index>(g->index[s]);
                              g->x[s] = source(row, 0), g->y[s] = source(row, 1),
                              g->z[s] = source(row, 2);
                          }
                      });
    return true;
}

/// Answers the queries of one padded cell from the points of its 3 x 3 x 3 block. A query is
/// certain when nothing outside the block can beat its answer: the answer is nearer than the
/// block's nearest face, or it is a miss and the face lies beyond the cap. Certain queries get
/// need = 0; the others are left to the tree.
struct CellAnswerer {
    const SourceGrid& g;
    const core::Points3f& reference;
    float bound;  ///< the squared cap (float max without one)
    double cap;   ///< metres, 0 = none
    std::vector<int32_t>& labels;
    std::vector<float>& dist2;
    std::vector<uint8_t>& need;
    std::span<const int32_t> source_labels;
    // scratch, per task: the block's points, cell by cell
    std::vector<float> cx, cy, cz, d2;
    std::vector<uint32_t> ci;
    struct Range {
        std::array<int, 3> offset;
        size_t begin, end;
    };
    std::vector<Range> ranges;

    /// The 27 offsets of a block, the own cell first, then by how many axes they step along (so
    /// the nearest cells come first and the far ones are mostly pruned).
    static const std::array<std::array<int, 3>, 27>& Offsets() {
        static const std::array<std::array<int, 3>, 27> offsets = [] {
            std::array<std::array<int, 3>, 27> o{};
            size_t k = 0;
            for (int steps = 0; steps <= 3; ++steps) {
                for (int z = -1; z <= 1; ++z)
                    for (int y = -1; y <= 1; ++y)
                        for (int x = -1; x <= 1; ++x)
                            if (std::abs(x) + std::abs(y) + std::abs(z) == steps)
                                o[k++] = {x, y, z};
            }
            return o;
        }();
        return offsets;
    }

    void Answer(int64_t cell, std::span<const uint32_t> queries) {
        const std::array<int64_t, 3> u = {cell % g.dims[0], (cell / g.dims[0]) % g.dims[1],
                                          cell / (g.dims[0] * g.dims[1])};
        cx.clear(), cy.clear(), cz.clear(), ci.clear(), ranges.clear();
        for (const std::array<int, 3>& o : Offsets()) {
            int64_t id = 0;
            bool inside = true;
            for (int a = 2; a >= 0; --a) {
                const int64_t v = u[static_cast<size_t>(a)] + o[static_cast<size_t>(a)];
                inside = inside && v >= 0 && v < g.dims[static_cast<size_t>(a)];
                id = id * g.dims[static_cast<size_t>(a)] + v;
            }
            if (!inside) continue;
            const uint32_t s0 = g.start[static_cast<size_t>(id)],
                           s1 = g.start[static_cast<size_t>(id) + 1];
            if (s0 == s1) continue;
            ranges.push_back({o, ci.size(), ci.size() + (s1 - s0)});
            cx.insert(cx.end(), g.x.begin() + s0, g.x.begin() + s1);
            cy.insert(cy.end(), g.y.begin() + s0, g.y.begin() + s1);
            cz.insert(cz.end(), g.z.begin() + s0, g.z.begin() + s1);
            ci.insert(ci.end(), g.index.begin() + s0, g.index.begin() + s1);
        }
        d2.resize(ci.size());
        for (const uint32_t q : queries) {
            const auto r = static_cast<Eigen::Index>(q);
            const float qx = reference(r, 0), qy = reference(r, 1), qz = reference(r, 2);
            // The query's distances to its own cell's faces (padded cell u spans
            // origin + (u - 1) * cell .. origin + u * cell).
            const double qd[3] = {qx, qy, qz};
            std::array<double, 3> below{}, above{};
            for (size_t a = 0; a < 3; ++a) {
                const double lo = g.origin[a] + static_cast<double>(u[a] - 1) * g.cell;
                below[a] = std::max(0.0, qd[a] - lo);
                above[a] = std::max(0.0, lo + g.cell - qd[a]);
            }
            Nearest best{bound};
            for (const Range& rg : ranges) {
                // A cell whose box is farther than the best so far holds no better point (the
                // slack covers the rounding of the float distances).
                double box2 = 0.0;
                for (size_t a = 0; a < 3; ++a) {
                    const int o = rg.offset[a];
                    const double f = o < 0 ? below[a] : o > 0 ? above[a] : 0.0;
                    box2 += f * f;
                }
                if (box2 > static_cast<double>(best.dist2) * (1.0 + 1e-5)) continue;
                for (size_t t = rg.begin; t < rg.end; ++t) {  // vectorises over the cell's points
                    const float ex = cx[t] - qx, ey = cy[t] - qy, ez = cz[t] - qz;
                    d2[t] = ex * ex + ey * ey + ez * ez;
                }
                for (size_t t = rg.begin; t < rg.end; ++t) {
                    if (d2[t] <= best.dist2) best.Offer(d2[t], ci[t]);
                }
            }
            // A point beyond the block is at least `margin` away (one cell past the own cell's
            // nearest face); the slack covers the rounding of the float distances.
            double margin = std::numeric_limits<double>::infinity();
            for (size_t a = 0; a < 3; ++a) margin = std::min({margin, below[a], above[a]});
            const double safe = (margin + g.cell) * (1.0 - 1e-6);
            const bool certain = best.found() ? static_cast<double>(best.dist2) < safe * safe
                                              : cap > 0.0 && cap < safe;
            if (!certain) continue;  // need[q] stays 1: the tree answers it
            need[q] = 0;
            if (best.found()) {
                dist2[q] = best.dist2;
                labels[q] = source_labels[best.index];
            } else {
                dist2[q] =
                    std::numeric_limits<float>::infinity();  // a miss: nothing within the cap
            }
        }
    }
};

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
    const auto n = static_cast<size_t>(reference.rows());
    std::vector<int32_t> labels(n, kMissLabel);
    std::vector<float> dist2(n, std::numeric_limits<float>::infinity());
    std::vector<uint8_t> need(n, 1);
    // The squared cap in float; a vertex exactly at the cap is kept.
    const float bound = options.max_distance > 0.0
                            ? static_cast<float>(options.max_distance * options.max_distance)
                            : std::numeric_limits<float>::max();

    // 1. The grid: every reference vertex inside the padded grid, answered cell by cell.
    SourceGrid grid;
    if (BuildSourceGrid(source, options.max_distance, &grid)) {
        std::vector<int64_t> cell_of(n);
        tbb::parallel_for(
            tbb::blocked_range<size_t>(0, n, 8192), [&](const tbb::blocked_range<size_t>& r) {
                for (size_t i = r.begin(); i != r.end(); ++i)
                    cell_of[i] = grid.CellOf(reference.row(static_cast<Eigen::Index>(i)).data());
            });
        std::vector<uint32_t> qstart, qorder;
        BucketByCell(cell_of, static_cast<int64_t>(grid.start.size()) - 1, &qstart, &qorder);
        std::vector<uint32_t> occupied;
        for (size_t c = 0; c + 1 < qstart.size(); ++c) {
            if (qstart[c + 1] > qstart[c]) occupied.push_back(static_cast<uint32_t>(c));
        }
        tbb::parallel_for(tbb::blocked_range<size_t>(0, occupied.size(), 64),
                          [&](const tbb::blocked_range<size_t>& r) {
                              CellAnswerer a{grid,   reference, bound, options.max_distance,
                                             labels, dist2,     need,  source_labels,
                                             {},     {},        {},    {},
                                             {},     {}};
                              for (size_t k = r.begin(); k != r.end(); ++k) {
                                  const uint32_t c = occupied[k];
                                  a.Answer(c, std::span<const uint32_t>(qorder).subspan(
                                                  qstart[c], qstart[c + 1] - qstart[c]));
                              }
                          });
        // Far outside the padded grid with a cap: farther than one cell (>= the cap) from every
        // source vertex, a miss.
        if (options.max_distance > 0.0) {
            for (size_t i = 0; i < n; ++i) {
                if (cell_of[i] < 0 && reference.row(static_cast<Eigen::Index>(i)).allFinite())
                    need[i] = 0;
            }
        }
    }

    // 2. The k-d tree for the rest (no grid, no cap, or near a block's face), same rule.
    std::vector<uint32_t> rest;
    for (size_t i = 0; i < n; ++i) {
        if (need[i] != 0) rest.push_back(static_cast<uint32_t>(i));
    }
    if (!rest.empty()) {
        // The source in Morton order, so that tree leaves are contiguous in memory.
        const std::vector<int32_t> order = core::MortonOrder(source);
        std::vector<uint32_t> original(order.begin(), order.end());
        const core::Points3f sorted = core::GatherRows(source, order);
        const PointsAdaptor adaptor{sorted};
        const KdTree tree(
            3, adaptor,
            nanoflann::KDTreeSingleIndexAdaptorParams(static_cast<size_t>(options.leaf_size)));
        const nanoflann::SearchParams params;
        tbb::parallel_for(
            tbb::blocked_range<size_t>(0, rest.size(), 1024),
            [&](const tbb::blocked_range<size_t>& r) {
                for (size_t k = r.begin(); k != r.end(); ++k) {
                    const uint32_t i = rest[k];
                    const auto row = static_cast<Eigen::Index>(i);
                    const float q[3] = {reference(row, 0), reference(row, 1), reference(row, 2)};
                    NearestResult result(bound, original);
                    tree.findNeighbors(result, q, params);
                    if (result.best().found()) {
                        dist2[i] = result.best().dist2;
                        labels[i] = source_labels[result.best().index];
                    }
                }
            });
    }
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

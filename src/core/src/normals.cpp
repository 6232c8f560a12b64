#include "utto/core/normals.hpp"

#include <tbb/parallel_for.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <string>

#include "utto/core/error.hpp"
#include "utto/core/knn.hpp"
#include "utto/core/median_distance.hpp"

namespace utto::core {
namespace {

/// Occupancy of the points in cubic cells over their bounding box (padded by one cell), and the
/// room's air: the largest 6-connected component of empty cells. Empty cells outside it are
/// enclosed (the inside of a closed piece of furniture) and block rays like surfaces do.
class Occupancy {
  public:
    Occupancy(const Points3f& positions, double cell) {
        lo_ = positions.colwise().minCoeff().cast<double>().transpose();
        hi_ = positions.colwise().maxCoeff().cast<double>().transpose();
        // At most 2^25 cells (labels of 128 MiB while the air is found): coarser cells for very
        // large scenes.
        const Eigen::Vector3d extent = hi_ - lo_;
        for (;;) {
            dims_ = ((extent / cell).array().floor() + 3.0).cast<int64_t>();
            if (dims_.prod() <= (int64_t{1} << 25)) break;
            cell *= 1.25;
        }
        cell_ = cell;
        origin_ = lo_ - Eigen::Vector3d::Constant(cell);
        const int64_t cells = dims_.prod();
        std::vector<uint8_t> occupied(static_cast<size_t>(cells), 0);
        for (int64_t i = 0; i < positions.rows(); ++i) {
            const int64_t c = Cell(positions.row(i).cast<double>().transpose());
            if (c >= 0) occupied[static_cast<size_t>(c)] = 1;
        }
        // Components of the empty cells (breadth first), then the largest is the air.
        std::vector<int32_t> component(static_cast<size_t>(cells), -1);
        std::vector<int64_t> sizes, queue;
        const int64_t step[3] = {1, dims_(0), dims_(0) * dims_(1)};
        for (int64_t start = 0; start < cells; ++start) {
            if (occupied[static_cast<size_t>(start)] || component[static_cast<size_t>(start)] >= 0)
                continue;
            const auto id = static_cast<int32_t>(sizes.size());
            queue.assign(1, start);
            component[static_cast<size_t>(start)] = id;
            for (size_t head = 0; head < queue.size(); ++head) {
                const int64_t c = queue[head];
                int64_t at[3] = {c % dims_(0), (c / dims_(0)) % dims_(1), c / step[2]};
                for (int a = 0; a < 3; ++a) {
                    for (const int d : {-1, 1}) {
                        if (at[a] + d < 0 || at[a] + d >= dims_(a)) continue;
                        const int64_t nb = c + d * step[a];
                        if (occupied[static_cast<size_t>(nb)] ||
                            component[static_cast<size_t>(nb)] >= 0)
                            continue;
                        component[static_cast<size_t>(nb)] = id;
                        queue.push_back(nb);
                    }
                }
            }
            sizes.push_back(static_cast<int64_t>(queue.size()));
        }
        const auto air =
            static_cast<int32_t>(std::max_element(sizes.begin(), sizes.end()) - sizes.begin());
        blocked_.assign(static_cast<size_t>((cells + 63) / 64), 0);
        occupied_.assign(blocked_.size(), 0);
        for (int64_t c = 0; c < cells; ++c) {
            const uint64_t bit = uint64_t{1} << (c & 63);
            if (occupied[static_cast<size_t>(c)]) occupied_[static_cast<size_t>(c >> 6)] |= bit;
            if (occupied[static_cast<size_t>(c)] || component[static_cast<size_t>(c)] != air)
                blocked_[static_cast<size_t>(c >> 6)] |= bit;
        }
    }
    [[nodiscard]] double cell() const { return cell_; }
    [[nodiscard]] const Eigen::Vector3d& lo() const { return lo_; }
    [[nodiscard]] const Eigen::Vector3d& hi() const { return hi_; }
    /// Linear index of the cell holding q, or -1 outside the padded box.
    [[nodiscard]] int64_t Cell(const Eigen::Vector3d& q) const {
        const Eigen::Vector3d f = (q - origin_) / cell_;
        int64_t c[3];
        for (int a = 0; a < 3; ++a) {
            if (!(f(a) >= 0.0)) return -1;
            c[a] = static_cast<int64_t>(f(a));
            if (c[a] >= dims_(a)) return -1;
        }
        return (c[2] * dims_(1) + c[1]) * dims_(0) + c[0];
    }
    /// A surface, or empty space enclosed away from the air.
    [[nodiscard]] bool Blocked(int64_t c) const {
        return ((blocked_[static_cast<size_t>(c >> 6)] >> (c & 63)) & 1U) != 0;
    }
    [[nodiscard]] bool Occupied(int64_t c) const {
        return ((occupied_[static_cast<size_t>(c >> 6)] >> (c & 63)) & 1U) != 0;
    }

  private:
    Eigen::Vector3d lo_, hi_, origin_;
    Eigen::Matrix<int64_t, 3, 1> dims_;
    double cell_ = 0.0;
    std::vector<uint64_t> blocked_, occupied_;
};

/// Metres of free space along `dir` from `p` (see NormalOrientationOptions): the distance to the
/// first blocked cell past the point's own surface, the distance at which the ray leaves the box
/// through a side or the bottom, or `max_run` when it leaves through the top or meets nothing.
double FreeRun(const Occupancy& occ, const Eigen::Vector3d& p, const Eigen::Vector3d& dir,
               double max_run) {
    const double step = 0.5 * occ.cell();
    bool leaving = true;  // still in the point's own surface (occupied cells next to it)
    for (double t = step; t <= max_run; t += step) {
        const Eigen::Vector3d q = p + t * dir;
        if (q.z() > occ.hi().z()) return max_run;  // above everything: open
        if ((q.array() < occ.lo().array()).any() || (q.array() > occ.hi().array()).any()) return t;
        const int64_t c = occ.Cell(q);
        if (c < 0) return t;
        if (leaving) {
            if (occ.Occupied(c) && t < 2.0 * occ.cell()) continue;
            leaving = false;
        }
        if (occ.Blocked(c)) return t;
    }
    return max_run;
}

/// Normal of the PCA plane of point i and its k nearest neighbours (sign arbitrary).
Eigen::Vector3f PcaNormal(const Points3f& positions, int64_t i, const KnnLists& knn) {
    Eigen::Vector3d mean = positions.row(i).cast<double>().transpose();
    int cnt = 1;
    for (int j = 0; j < knn.k; ++j) {
        const int32_t nb = knn.index[static_cast<size_t>(i * knn.k + j)];
        if (nb < 0) continue;
        mean += positions.row(nb).cast<double>().transpose();
        ++cnt;
    }
    mean /= cnt;
    const Eigen::Vector3d d0 = positions.row(i).cast<double>().transpose() - mean;
    Eigen::Matrix3d cov = d0 * d0.transpose();
    for (int j = 0; j < knn.k; ++j) {
        const int32_t nb = knn.index[static_cast<size_t>(i * knn.k + j)];
        if (nb < 0) continue;
        const Eigen::Vector3d d = positions.row(nb).cast<double>().transpose() - mean;
        cov += d * d.transpose();
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
    return eig.eigenvectors().col(0).cast<float>();
}

/// PcaNormal of every point into `normals` (rows as many as the positions), in parallel.
void FitPcaNormals(const Points3f& positions, const KnnLists& knn, Points3f* normals) {
    tbb::parallel_for(tbb::blocked_range<int64_t>(0, positions.rows(), 2048),
                      [&](const tbb::blocked_range<int64_t>& r) {
                          for (int64_t i = r.begin(); i != r.end(); ++i)
                              normals->row(i) = PcaNormal(positions, i, knn).transpose();
                      });
}

/// Each row scaled to unit length; a zero row becomes (0, 0, 1).
void NormaliseOrUp(Points3f* normals) {
    for (int64_t i = 0; i < normals->rows(); ++i) {
        const float len = normals->row(i).norm();
        if (len > 0.0f)
            normals->row(i) /= len;
        else
            normals->row(i) << 0.0f, 0.0f, 1.0f;
    }
}

}  // namespace

void NormalOrientationOptions::Validate() const {
    if (!(voxel >= 0.0))
        throw ConfigError("normal orientation voxel = " + std::to_string(voxel) +
                          ": must be >= 0 (0 = from the spacing)");
    if (!(max_run > 0.0))
        throw ConfigError("normal orientation max_run = " + std::to_string(max_run) +
                          ": must be > 0");
    if (smoothing_rounds < 0)
        throw ConfigError("normal orientation smoothing_rounds = " +
                          std::to_string(smoothing_rounds) + ": must be >= 0");
}

NormalOrientationReport OrientNormalsTowardsFreeSpace(const Points3f& positions,
                                                      const std::vector<int32_t>& neighbours, int k,
                                                      double spacing, Points3f* normals,
                                                      const NormalOrientationOptions& options) {
    options.Validate();
    const int64_t n = positions.rows();
    NormalOrientationReport report;
    if (n == 0) return report;
    if (normals->rows() != n) throw Error("OrientNormalsTowardsFreeSpace: normals differ in rows");
    if (neighbours.size() != static_cast<size_t>(n) * static_cast<size_t>(std::max(k, 0)))
        throw Error("OrientNormalsTowardsFreeSpace: neighbour lists are not n x k");
    const double cell = options.voxel > 0.0 ? options.voxel : std::max(0.02, 2.5 * spacing);
    const Occupancy occ(positions, cell);
    report.voxel = occ.cell();

    // Each point's vote: its normal scaled by how much longer the free run is on its side.
    Points3f vote(n, 3);
    tbb::parallel_for(tbb::blocked_range<int64_t>(0, n, 1024),
                      [&](const tbb::blocked_range<int64_t>& r) {
                          for (int64_t i = r.begin(); i != r.end(); ++i) {
                              const Eigen::Vector3d p = positions.row(i).cast<double>().transpose();
                              const Eigen::Vector3d d = normals->row(i).cast<double>().transpose();
                              const double plus = FreeRun(occ, p, d, options.max_run);
                              const double minus = FreeRun(occ, p, -d, options.max_run);
                              vote.row(i) = normals->row(i) * static_cast<float>(plus - minus);
                          }
                      });
    std::vector<int8_t> own_sign(static_cast<size_t>(n));
    for (int64_t i = 0; i < n; ++i) {
        const float v = normals->row(i).dot(vote.row(i));
        own_sign[static_cast<size_t>(i)] = static_cast<int8_t>((v > 0.0f) - (v < 0.0f));
    }
    // Smoothing: each round replaces a vote by the mean of its own and its neighbours' (Jacobi).
    Points3f next(n, 3);
    for (int round = 0; round < options.smoothing_rounds; ++round) {
        tbb::parallel_for(tbb::blocked_range<int64_t>(0, n, 2048),
                          [&](const tbb::blocked_range<int64_t>& r) {
                              for (int64_t i = r.begin(); i != r.end(); ++i) {
                                  Eigen::RowVector3f s = vote.row(i);
                                  int cnt = 1;
                                  for (int j = 0; j < k; ++j) {
                                      const int32_t nb = neighbours[static_cast<size_t>(i * k + j)];
                                      if (nb < 0) continue;
                                      s += vote.row(nb);
                                      ++cnt;
                                  }
                                  next.row(i) = s / static_cast<float>(cnt);
                              }
                          });
        vote.swap(next);
    }
    for (int64_t i = 0; i < n; ++i) {
        const float own = normals->row(i).dot(vote.row(i));
        const int sign = (own > 0.0f) - (own < 0.0f);
        if (sign != 0 && own_sign[static_cast<size_t>(i)] == -sign) ++report.overruled;
        if (own < 0.0f) {
            normals->row(i) = -normals->row(i);
        } else if (own == 0.0f) {
            ++report.undecided;
            if ((*normals)(i, 2) < 0.0f) normals->row(i) = -normals->row(i);
        }
    }
    return report;
}

Points3f EstimateNormals(const Points3f& positions, const Faces3i& faces, int k, bool* oriented,
                         const NormalOrientationOptions* orientation,
                         NormalOrientationReport* report) {
    const int64_t n = positions.rows();
    Points3f normals = Points3f::Zero(n, 3);
    if (faces.rows() > 0) {
        for (int64_t f = 0; f < faces.rows(); ++f) {
            const Eigen::Vector3f a = positions.row(faces(f, 0)), b = positions.row(faces(f, 1)),
                                  c = positions.row(faces(f, 2));
            const Eigen::RowVector3f area_normal =
                (b - a).cross(c - a).transpose();  // |.| = 2 * area
            for (int j = 0; j < 3; ++j) normals.row(faces(f, j)) += area_normal;
        }
        *oriented = true;
    } else {
        const KnnLists knn = KnnSelf(positions.data(), n, 3, std::max(k, 3));
        FitPcaNormals(positions, knn, &normals);
        *oriented = orientation != nullptr;
        if (orientation != nullptr) {
            // The spacing: median distance to the nearest neighbour.
            std::vector<float> nearest;
            nearest.reserve(static_cast<size_t>(n));
            for (int64_t i = 0; i < n; ++i) {
                if (knn.index[static_cast<size_t>(i * knn.k)] >= 0)
                    nearest.push_back(knn.sqdist[static_cast<size_t>(i * knn.k)]);
            }
            const double spacing = MedianDistance(std::move(nearest));
            const NormalOrientationReport r = OrientNormalsTowardsFreeSpace(
                positions, knn.index, knn.k, spacing, &normals, *orientation);
            if (report != nullptr) *report = r;
        }
    }
    NormaliseOrUp(&normals);
    return normals;
}

Points3f PcaNormals(const Points3f& positions, const KnnLists& knn) {
    if (knn.num_queries != positions.rows())
        throw Error("PcaNormals: " + std::to_string(knn.num_queries) + " neighbour lists for " +
                    std::to_string(positions.rows()) + " points");
    Points3f normals = Points3f::Zero(positions.rows(), 3);
    FitPcaNormals(positions, knn, &normals);
    NormaliseOrUp(&normals);
    return normals;
}

Points3f EstimateNormals(const Points3f& positions, const Faces3i& faces, int k, bool* oriented) {
    const NormalOrientationOptions defaults;
    return EstimateNormals(positions, faces, k, oriented, &defaults);
}

}  // namespace utto::core

#include "utto/core/graph.hpp"

#include <tbb/parallel_for.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <numeric>
#include <string>

#include "feature_knn.hpp"
#include "utto/core/error.hpp"
#include "utto/core/median_distance.hpp"

namespace utto::core {
namespace {

/// Builds the CSR structure of the symmetric union of directed pairs (src[e], dst[e]).
SparseGraph SymmetricUnion(const std::vector<int32_t>& src, const std::vector<int32_t>& dst,
                           int64_t n) {
    SparseGraph g;
    g.num_vertices = n;
    std::vector<int64_t> count(static_cast<size_t>(n) + 1, 0);
    for (size_t e = 0; e < src.size(); ++e) {
        if (src[e] == dst[e]) continue;
        ++count[static_cast<size_t>(src[e]) + 1];
        ++count[static_cast<size_t>(dst[e]) + 1];
    }
    std::partial_sum(count.begin(), count.end(), count.begin());
    std::vector<int32_t> raw(static_cast<size_t>(count.back()));
    std::vector<int64_t> fill(count.begin(), count.end() - 1);
    for (size_t e = 0; e < src.size(); ++e) {
        if (src[e] == dst[e]) continue;
        raw[static_cast<size_t>(fill[static_cast<size_t>(src[e])]++)] = dst[e];
        raw[static_cast<size_t>(fill[static_cast<size_t>(dst[e])]++)] = src[e];
    }
    std::vector<int64_t> unique_count(static_cast<size_t>(n), 0);
    tbb::parallel_for(tbb::blocked_range<int64_t>(0, n, 4096),
                      [&](const tbb::blocked_range<int64_t>& r) {
                          for (int64_t i = r.begin(); i != r.end(); ++i) {
                              auto b = raw.begin() + count[static_cast<size_t>(i)],
                                   e = raw.begin() + count[static_cast<size_t>(i) + 1];
                              std::sort(b, e);
                              unique_count[static_cast<size_t>(i)] = std::unique(b, e) - b;
                          }
                      });
    g.row_ptr.assign(static_cast<size_t>(n) + 1, 0);
    for (int64_t i = 0; i < n; ++i)
        g.row_ptr[static_cast<size_t>(i) + 1] =
            g.row_ptr[static_cast<size_t>(i)] + unique_count[static_cast<size_t>(i)];
    g.col.resize(static_cast<size_t>(g.row_ptr.back()));
    g.weight.assign(g.col.size(), 0.0f);
    tbb::parallel_for(tbb::blocked_range<int64_t>(0, n, 4096),
                      [&](const tbb::blocked_range<int64_t>& r) {
                          for (int64_t i = r.begin(); i != r.end(); ++i) {
                              std::copy_n(raw.begin() + count[static_cast<size_t>(i)],
                                          unique_count[static_cast<size_t>(i)],
                                          g.col.begin() + g.row_ptr[static_cast<size_t>(i)]);
                          }
                      });
    return g;
}

/// Fills g.weight[e] = f(i, j) for every stored entry; f must be symmetric.
template <typename F>
void FillWeights(SparseGraph* g, F&& f) {
    tbb::parallel_for(tbb::blocked_range<int64_t>(0, g->num_vertices, 2048),
                      [&](const tbb::blocked_range<int64_t>& r) {
                          for (int64_t i = r.begin(); i != r.end(); ++i) {
                              for (int64_t e = g->row_ptr[static_cast<size_t>(i)];
                                   e < g->row_ptr[static_cast<size_t>(i) + 1]; ++e) {
                                  g->weight[static_cast<size_t>(e)] =
                                      f(i, g->col[static_cast<size_t>(e)]);
                              }
                          }
                      });
}

}  // namespace

SparseGraph SymmetrizeKnn(const KnnLists& knn, int64_t num_vertices) {
    const int64_t n = num_vertices;
    const int k = knn.k;
    auto at = [&](int64_t i, int j) { return static_cast<size_t>(i * k + j); };
    // Reverse lists: rev[rstart[j] ..) = the queries that list j (with the pair's distance), in
    // increasing order.
    std::vector<int64_t> rstart(static_cast<size_t>(n) + 1, 0);
    for (int64_t i = 0; i < knn.num_queries; ++i) {
        for (int j = 0; j < k; ++j) {
            const int32_t nb = knn.index[at(i, j)];
            if (nb >= 0 && nb != i) ++rstart[static_cast<size_t>(nb) + 1];
        }
    }
    std::partial_sum(rstart.begin(), rstart.end(), rstart.begin());
    std::vector<std::pair<int32_t, float>> rev(static_cast<size_t>(rstart.back()));
    std::vector<int64_t> fill(rstart.begin(), rstart.end() - 1);
    for (int64_t i = 0; i < knn.num_queries; ++i) {
        for (int j = 0; j < k; ++j) {
            const int32_t nb = knn.index[at(i, j)];
            if (nb >= 0 && nb != i)
                rev[static_cast<size_t>(fill[static_cast<size_t>(nb)]++)] = {
                    static_cast<int32_t>(i), knn.sqdist[at(i, j)]};
        }
    }
    // Row i = its own (sorted) list merged with its reverse list, duplicates removed.
    auto merge_row = [&](int64_t i, std::vector<std::pair<int32_t, float>>& own, int32_t* out,
                         float* out_d2) {
        own.clear();
        if (i < knn.num_queries) {
            for (int j = 0; j < k; ++j) {
                const int32_t nb = knn.index[at(i, j)];
                if (nb >= 0 && nb != i) own.emplace_back(nb, knn.sqdist[at(i, j)]);
            }
        }
        std::sort(own.begin(), own.end());
        const auto* r = rev.data() + rstart[static_cast<size_t>(i)];
        const auto* r_end = rev.data() + rstart[static_cast<size_t>(i) + 1];
        size_t a = 0;
        int64_t count = 0;
        int32_t last = -1;
        while (a < own.size() || r != r_end) {
            const auto& v =
                (r == r_end || (a < own.size() && own[a].first < r->first)) ? own[a++] : *r++;
            if (v.first == last) continue;
            out[count] = v.first;
            out_d2[count] = v.second;
            last = v.first;
            ++count;
        }
        return count;
    };
    // Merge once into slots of the upper-bound size (own list + reverse list), then compact.
    auto bound = [&](int64_t i) {
        return (i < knn.num_queries ? k : 0) +
               (rstart[static_cast<size_t>(i) + 1] - rstart[static_cast<size_t>(i)]);
    };
    std::vector<int64_t> slot(static_cast<size_t>(n) + 1, 0);
    for (int64_t i = 0; i < n; ++i)
        slot[static_cast<size_t>(i) + 1] = slot[static_cast<size_t>(i)] + bound(i);
    std::vector<int32_t> tmp_col(static_cast<size_t>(slot.back()));
    std::vector<float> tmp_d2(tmp_col.size());
    std::vector<int64_t> len(static_cast<size_t>(n));
    tbb::parallel_for(tbb::blocked_range<int64_t>(0, n, 4096),
                      [&](const tbb::blocked_range<int64_t>& rg) {
                          std::vector<std::pair<int32_t, float>> own;
                          for (int64_t i = rg.begin(); i != rg.end(); ++i) {
                              const auto off = static_cast<size_t>(slot[static_cast<size_t>(i)]);
                              len[static_cast<size_t>(i)] =
                                  merge_row(i, own, tmp_col.data() + off, tmp_d2.data() + off);
                          }
                      });
    SparseGraph g;
    g.num_vertices = n;
    g.row_ptr.assign(static_cast<size_t>(n) + 1, 0);
    std::partial_sum(len.begin(), len.end(), g.row_ptr.begin() + 1);
    g.col.resize(static_cast<size_t>(g.row_ptr.back()));
    g.weight.resize(g.col.size());
    tbb::parallel_for(
        tbb::blocked_range<int64_t>(0, n, 4096), [&](const tbb::blocked_range<int64_t>& rg) {
            for (int64_t i = rg.begin(); i != rg.end(); ++i) {
                const auto from = static_cast<std::ptrdiff_t>(slot[static_cast<size_t>(i)]);
                const auto to = static_cast<std::ptrdiff_t>(g.row_ptr[static_cast<size_t>(i)]);
                std::copy_n(tmp_col.begin() + from, len[static_cast<size_t>(i)],
                            g.col.begin() + to);
                std::copy_n(tmp_d2.begin() + from, len[static_cast<size_t>(i)],
                            g.weight.begin() + to);
            }
        });
    return g;
}

double MedianNeighbourDistance(const KnnLists& knn) {
    std::vector<float> d2;
    d2.reserve(knn.sqdist.size());
    for (size_t e = 0; e < knn.index.size(); ++e) {
        if (knn.index[e] >= 0) d2.push_back(knn.sqdist[e]);
    }
    return MedianDistance(std::move(d2));
}

void GeometricGraphOptions::Validate() const {
    if (k < 1) throw ConfigError("geo.k = " + std::to_string(k) + ": must be >= 1");
    if (!(sigma >= 0.0))
        throw ConfigError("geo.sigma = " + std::to_string(sigma) + ": must be >= 0 (0 = median)");
    if (!(plane >= 0.0))
        throw ConfigError("geo.plane = " + std::to_string(plane) + ": must be >= 0 (0 = off)");
}

nlohmann::json GeometricGraphOptions::ToJson() const {
    return {{"source", source == GeometricGraphSource::kKnn ? "knn" : "mesh"},
            {"k", k},
            {"sigma", sigma},
            {"oriented_normals", oriented_normals},
            {"plane", plane}};
}

void FeatureGraphOptions::Validate() const {
    if (k < 1) throw ConfigError("sem.k = " + std::to_string(k) + ": must be >= 1");
    if (!(sigma >= 0.0))
        throw ConfigError("sem.sigma = " + std::to_string(sigma) + ": must be >= 0 (0 = median)");
    if (!(radius >= 0.0))
        throw ConfigError("sem.radius = " + std::to_string(radius) +
                          ": must be >= 0 (0 = unrestricted)");
    if (search_dims < 1)
        throw ConfigError("sem.search_dims = " + std::to_string(search_dims) + ": must be >= 1");
    if (candidates < 1)
        throw ConfigError("sem.candidates = " + std::to_string(candidates) + ": must be >= 1");
}

nlohmann::json FeatureGraphOptions::ToJson() const {
    return {{"k", k},
            {"sigma", sigma},
            {"radius", radius},
            {"search_dims", search_dims},
            {"candidates", candidates}};
}

SparseGraph BuildGeometricGraph(const Points3f& positions, const Points3f& normals,
                                const Faces3i& faces, const GeometricGraphOptions& options) {
    options.Validate();
    const int64_t n = positions.rows();
    SparseGraph g;
    double sigma = options.sigma;
    if (options.source == GeometricGraphSource::kMeshEdges) {
        if (faces.rows() == 0) throw Error("geo.source = mesh: the scene has no faces");
        std::vector<int32_t> src, dst;
        for (int64_t f = 0; f < faces.rows(); ++f) {
            for (int c = 0; c < 3; ++c) {
                src.push_back(faces(f, c));
                dst.push_back(faces(f, (c + 1) % 3));
            }
        }
        g = SymmetricUnion(src, dst, n);
        // Like SymmetrizeKnn, leave |p_i - p_j|^2 in the weights for the affinity pass below.
        FillWeights(&g, [&](int64_t i, int32_t j) {
            return (positions.row(i) - positions.row(j)).squaredNorm();
        });
        if (sigma == 0.0) sigma = MedianDistance(g.weight);
    } else {
        const KnnLists knn = KnnSelf(positions.data(), n, 3, options.k);
        g = SymmetrizeKnn(knn, n);
        if (sigma == 0.0) sigma = MedianNeighbourDistance(knn);
    }
    if (sigma <= 0.0)
        sigma = 1e-3;  // every neighbour coincides: any positive bandwidth gives weight 1
    g.sigma = sigma;
    const float inv_s2 = static_cast<float>(1.0 / (sigma * sigma));
    const bool have_normals = normals.rows() == n && n > 0;
    const bool oriented = options.oriented_normals;
    const bool plane = have_normals && options.plane > 0.0;
    const auto inv_t2 = static_cast<float>(plane ? 1.0 / std::pow(options.plane * sigma, 2) : 0.0);
    tbb::parallel_for(
        tbb::blocked_range<int64_t>(0, n, 2048), [&](const tbb::blocked_range<int64_t>& r) {
            for (int64_t i = r.begin(); i != r.end(); ++i) {
                for (int64_t e = g.row_ptr[static_cast<size_t>(i)];
                     e < g.row_ptr[static_cast<size_t>(i) + 1]; ++e) {
                    const int32_t j = g.col[static_cast<size_t>(e)];
                    float s = std::exp(-g.weight[static_cast<size_t>(e)] *
                                       inv_s2);  // the weight holds |p_i - p_j|^2
                    if (have_normals) {
                        const float dot = normals.row(i).dot(normals.row(j));
                        s *= oriented ? std::max(0.0f, dot) : std::abs(dot);
                        if (plane) {
                            const Eigen::RowVector3f dp = positions.row(j) - positions.row(i);
                            const float a = normals.row(i).dot(dp);
                            const float b = normals.row(j).dot(dp);
                            s *= std::exp(-(a * a + b * b) * inv_t2);
                        }
                    }
                    g.weight[static_cast<size_t>(e)] = s;
                }
            }
        });
    return g;
}

SparseGraph BuildFeatureGraph(const MatrixXfR& phi, const Points3f& positions,
                              const FeatureGraphOptions& options) {
    options.Validate();
    const int64_t n = phi.rows();
    const int e = static_cast<int>(phi.cols());
    if (positions.rows() != n) {
        throw Error("feature graph: phi has " + std::to_string(n) + " rows for " +
                    std::to_string(positions.rows()) + " vertices");
    }
    std::vector<int32_t> valid;  // compact index -> vertex
    for (int64_t i = 0; i < n; ++i) {
        if (phi.row(i).squaredNorm() > 0.0f) valid.push_back(static_cast<int32_t>(i));
    }
    const auto m = static_cast<int64_t>(valid.size());
    const int k = static_cast<int>(std::min<int64_t>(options.k, std::max<int64_t>(m - 1, 0)));
    KnnLists knn;
    knn.num_queries = m;
    knn.k = std::max(k, 1);
    knn.index.assign(static_cast<size_t>(m) * static_cast<size_t>(knn.k), -1);
    knn.sqdist.assign(knn.index.size(), 0.0f);
    auto exact_d2 = [&](int32_t a, int32_t b) {
        return (phi.row(valid[static_cast<size_t>(a)]) - phi.row(valid[static_cast<size_t>(b)]))
            .squaredNorm();
    };

    if (k > 0 && options.radius > 0.0) {
        Points3f pts(m, 3);
        for (int64_t a = 0; a < m; ++a) pts.row(a) = positions.row(valid[static_cast<size_t>(a)]);
        const KdTree tree(pts.data(), m, 3);
        tbb::parallel_for(
            tbb::blocked_range<int64_t>(0, m, 256), [&](const tbb::blocked_range<int64_t>& r) {
                std::vector<int32_t> idx;
                std::vector<float> d2;
                std::vector<std::pair<float, int32_t>> cand;
                for (int64_t a = r.begin(); a != r.end(); ++a) {
                    tree.Radius(pts.data() + a * 3, static_cast<float>(options.radius), &idx, &d2);
                    cand.clear();
                    for (int32_t b : idx) {
                        if (b != a) cand.emplace_back(exact_d2(static_cast<int32_t>(a), b), b);
                    }
                    const size_t take = std::min(cand.size(), static_cast<size_t>(k));
                    std::partial_sort(cand.begin(),
                                      cand.begin() + static_cast<std::ptrdiff_t>(take), cand.end());
                    for (size_t t = 0; t < take; ++t) {
                        knn.index[static_cast<size_t>(a) * static_cast<size_t>(k) + t] =
                            cand[t].second;
                        knn.sqdist[static_cast<size_t>(a) * static_cast<size_t>(k) + t] =
                            cand[t].first;
                    }
                }
            });
    } else if (k > 0) {
        MatrixXfR x(m, e);  // the seen rows, contiguous
        tbb::parallel_for(int64_t{0}, m,
                          [&](int64_t a) { x.row(a) = phi.row(valid[static_cast<size_t>(a)]); });
        KnnLists found;
        if (e <= options.search_dims) {
            found = KnnSelf(x.data(), m, e, k);  // exact in few dimensions
        } else {
            // Leading principal components order the rows; neighbours are ranked by the full
            // distance.
            const int p = options.search_dims;
            const Eigen::RowVectorXf mu = x.colwise().mean();
            // Covariance from fixed row blocks summed in order (parallel, thread-count
            // independent).
            constexpr int64_t kCovBlock = 8192;
            const int64_t blocks = (m + kCovBlock - 1) / kCovBlock;
            std::vector<Eigen::MatrixXd> part(static_cast<size_t>(blocks));
            tbb::parallel_for(int64_t{0}, blocks, [&](int64_t b) {
                const int64_t r0 = b * kCovBlock, rows = std::min(kCovBlock, m - r0);
                const MatrixXfR centred = x.middleRows(r0, rows).rowwise() - mu;
                part[static_cast<size_t>(b)] = (centred.transpose() * centred).cast<double>();
            });
            Eigen::MatrixXd cov = Eigen::MatrixXd::Zero(e, e);
            for (const Eigen::MatrixXd& c : part) cov += c;
            const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(cov);
            const Eigen::MatrixXf basis = eig.eigenvectors().rightCols(p).cast<float>();
            MatrixXfR search(m, p);
            tbb::parallel_for(int64_t{0}, blocks, [&](int64_t b) {
                const int64_t r0 = b * kCovBlock, rows = std::min(kCovBlock, m - r0);
                search.middleRows(r0, rows) = (x.middleRows(r0, rows).rowwise() - mu) * basis;
            });
            const int window = std::max(k, (k * options.candidates + 1) / 2);
            found = detail::WindowedKnn(x, search, k, window);
        }
        knn.index = std::move(found.index);
        knn.sqdist = std::move(found.sqdist);
    }
    // Back to vertex indices.
    for (int32_t& idx : knn.index) {
        if (idx >= 0) idx = valid[static_cast<size_t>(idx)];
    }
    KnnLists global;
    global.num_queries = n;
    global.k = knn.k;
    global.index.assign(static_cast<size_t>(n) * static_cast<size_t>(knn.k), -1);
    global.sqdist.assign(global.index.size(), 0.0f);
    for (int64_t a = 0; a < m; ++a) {
        const size_t src = static_cast<size_t>(a) * static_cast<size_t>(knn.k);
        const size_t dst =
            static_cast<size_t>(valid[static_cast<size_t>(a)]) * static_cast<size_t>(knn.k);
        std::copy_n(knn.index.begin() + static_cast<std::ptrdiff_t>(src), knn.k,
                    global.index.begin() + static_cast<std::ptrdiff_t>(dst));
        std::copy_n(knn.sqdist.begin() + static_cast<std::ptrdiff_t>(src), knn.k,
                    global.sqdist.begin() + static_cast<std::ptrdiff_t>(dst));
    }
    SparseGraph g = SymmetrizeKnn(global, n);
    double sigma = options.sigma > 0.0 ? options.sigma : MedianNeighbourDistance(global);
    if (sigma <= 0.0) {
        // Most neighbours are exact copies (features constant over regions): the bandwidth comes
        // from the pairs that differ, so that those are not all cut to weight 0.
        std::vector<float> d2;
        for (size_t q = 0; q < global.index.size(); ++q) {
            if (global.index[q] >= 0 && global.sqdist[q] > 0.0f) d2.push_back(global.sqdist[q]);
        }
        sigma = d2.empty() ? 1e-6 : MedianDistance(std::move(d2));
        if (sigma <= 0.0) sigma = 1e-6;
    }
    g.sigma = sigma;
    const float inv_s2 = static_cast<float>(1.0 / (sigma * sigma));
    for (float& w : g.weight) w = std::exp(-w * inv_s2);  // SymmetrizeKnn kept |phi_i - phi_j|^2
    return g;
}

EdgeGate ParseEdgeGate(const std::string& name) {
    if (name == "none") return EdgeGate::kNone;
    if (name == "uncertain") return EdgeGate::kUncertain;
    throw ConfigError("edge gate = " + name + ": must be none or uncertain");
}

const char* EdgeGateName(EdgeGate gate) {
    return gate == EdgeGate::kUncertain ? "uncertain" : "none";
}

void GateEdges(SparseGraph& g, std::span<const float> w, EdgeGate gate) {
    if (static_cast<int64_t>(w.size()) != g.num_vertices) {
        throw Error("GateEdges: " + std::to_string(w.size()) + " weights for a graph of " +
                    std::to_string(g.num_vertices) + " vertices");
    }
    if (gate == EdgeGate::kNone) return;
    tbb::parallel_for(int64_t{0}, g.num_vertices, [&](int64_t i) {
        const float wi = w[static_cast<size_t>(i)];
        for (int64_t q = g.row_ptr[static_cast<size_t>(i)];
             q < g.row_ptr[static_cast<size_t>(i) + 1]; ++q) {
            const float wj = w[static_cast<size_t>(g.col[static_cast<size_t>(q)])];
            g.weight[static_cast<size_t>(q)] *= 1.0f - std::min(wi, wj);
        }
    });
}

}  // namespace utto::core

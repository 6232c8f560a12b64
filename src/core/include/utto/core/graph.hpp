#pragma once
// Symmetric affinity graphs for the consistency terms E_geo and E_sem (METHOD §2.3).

#include <cstdint>
#include <nlohmann/json_fwd.hpp>
#include <span>
#include <string>
#include <vector>

#include "utto/core/knn.hpp"
#include "utto/core/normals.hpp"
#include "utto/core/types.hpp"

namespace utto::core {

/// A symmetric weighted graph without self loops in CSR form: the neighbours of vertex i are
/// col[row_ptr[i] .. row_ptr[i+1]) in increasing order, with affinities weight[...] (S_ij = S_ji).
struct SparseGraph {
    int64_t num_vertices = 0;
    std::vector<int64_t> row_ptr{0};
    std::vector<int32_t> col;
    std::vector<float> weight;
    double sigma = 0.0;  ///< the bandwidth used for the affinities

    [[nodiscard]] int64_t NumEdges() const { return static_cast<int64_t>(col.size()) / 2; }
};

/// The union of the directed k-NN relations made symmetric: (i, j) is an edge when j is among
/// the neighbours of i or i among those of j. Rows are sorted and duplicate-free; each weight
/// holds the pair's squared distance from the lists.
SparseGraph SymmetrizeKnn(const KnnLists& knn, int64_t num_vertices);

/// Median of the (non-squared) neighbour distances of the k-NN lists; 0 when there are none.
double MedianNeighbourDistance(const KnnLists& knn);

enum class GeometricGraphSource { kKnn, kMeshEdges };

struct GeometricGraphOptions {
    GeometricGraphSource source = GeometricGraphSource::kKnn;
    int k = 10;          ///< neighbours per vertex for the k-NN graph
    double sigma = 0.0;  ///< sigma_g in metres; 0 = the median neighbour distance
    /// Normals whose sign is arbitrary (PCA without orientation) use |n_i . n_j| instead of
    /// max(0, n_i . n_j).
    bool oriented_normals = true;
    /// With normals: S^g_ij also falls with each point's distance from the other's tangent plane,
    /// exp(-((n_i . (p_j - p_i))^2 + (n_j . (p_j - p_i))^2) / (plane * sigma_g)^2); 0 = off.
    /// Parallel surfaces a few centimetres apart (a shelf over a shelf, a seat over a frame) and
    /// the two sides of a crease stop smoothing into each other.
    double plane = 0.5;
    void Validate() const;
    /// The fields under their names, for run records.
    [[nodiscard]] nlohmann::json ToJson() const;
};

/// E_g with S^g_ij = exp(-|p_i - p_j|^2 / sigma_g^2) * max(0, n_i . n_j) (METHOD §2.3), times the
/// tangent-plane factor of GeometricGraphOptions::plane. With no
/// normals (0 rows) the normal factor is 1. Mesh-edge graphs use the faces' edges.
SparseGraph BuildGeometricGraph(const Points3f& positions, const Points3f& normals,
                                const Faces3i& faces, const GeometricGraphOptions& options);

struct FeatureGraphOptions {
    int k = 10;  ///< neighbours per vertex in phi space
    /// sigma_s; 0 = the median neighbour distance in phi space (of the pairs that differ, when
    /// most neighbours are exact copies)
    double sigma = 0.0;
    double radius = 0.0;  ///< > 0: neighbours only within this spatial radius (metres)
    int search_dims =
        4;  ///< phi with more columns: order rows along curves on this many principal components
    int candidates = 2;  ///< candidates per neighbour from each curve order (window = candidates *
                         ///< k / 2 each side)
    void Validate() const;
    /// The fields under their names, for run records.
    [[nodiscard]] nlohmann::json ToJson() const;
};

/// E_s with S^s_ij = exp(-|phi_i - phi_j|^2 / sigma_s^2) over a symmetric k-NN graph in phi space.
/// Rows of phi that are all zero (vertices seen in no rendering) get no edges. When phi has more
/// than `search_dims` columns, neighbours are found approximately: candidates from windows along
/// space-filling-curve orders of the leading principal components, ranked by the exact distance,
/// then one round of neighbours of neighbours.
SparseGraph BuildFeatureGraph(const MatrixXfR& phi, const Points3f& positions,
                              const FeatureGraphOptions& options);

/// How the data weights w_v gate a graph's affinities.
enum class EdgeGate {
    kNone,       ///< S_ij as built
    kUncertain,  ///< S_ij * (1 - min(w_i, w_j)): two confident vertices are not smoothed together
};

/// "none" or "uncertain"; throws ConfigError otherwise.
EdgeGate ParseEdgeGate(const std::string& name);
[[nodiscard]] const char* EdgeGateName(EdgeGate gate);

/// Scales every affinity of `graph` by the gate of its two ends' weights (one per vertex, in the
/// graph's vertex order). The graph stays symmetric and non-negative. Throws Error when the weights
/// do not match the graph's vertices.
void GateEdges(SparseGraph& graph, std::span<const float> weights, EdgeGate gate);

}  // namespace utto::core

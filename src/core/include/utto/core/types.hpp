#pragma once
// Basic matrix and scene types shared by every layer.

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace utto::core {

/// Row-major dynamic float matrix: per-vertex embeddings and probabilities (V x d, V x C).
using MatrixXfR = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
/// Row-major dynamic double matrix: the solver's right-hand sides and iterates (V x C).
using MatrixXdR = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
/// Row-major V x 3 float matrix: positions or normals, one contiguous array.
using Points3f = Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>;
/// Row-major F x 3 integer matrix of triangle vertex indices.
using Faces3i = Eigen::Matrix<int32_t, Eigen::Dynamic, 3, Eigen::RowMajor>;
/// Row-major V x 3 8-bit colours (label palettes and colormaps only, never scene colour).
using Colors3u = Eigen::Matrix<uint8_t, Eigen::Dynamic, 3, Eigen::RowMajor>;

/// A geometry-only scene: vertices, optional normals, optional triangles and named per-vertex
/// scalar attributes (label, uncertainty, instance, ...). Colours are present only when a reader
/// was asked to keep them or when a writer is given a palette.
struct Scene {
    Points3f positions;
    Points3f normals;  ///< empty (0 rows) when absent
    Faces3i faces;     ///< empty (0 rows) when the scene is a point cloud
    Colors3u colors;   ///< empty unless explicitly requested or written as a palette
    std::map<std::string, std::vector<double>> scalars;       ///< per-vertex extra properties
    std::map<std::string, std::vector<double>> face_scalars;  ///< per-triangle extra properties

    [[nodiscard]] int64_t NumVertices() const { return positions.rows(); }
    [[nodiscard]] bool HasNormals() const {
        return normals.rows() == positions.rows() && normals.rows() > 0;
    }
    [[nodiscard]] bool HasFaces() const { return faces.rows() > 0; }
    [[nodiscard]] bool HasColors() const {
        return colors.rows() == positions.rows() && colors.rows() > 0;
    }
};

}  // namespace utto::core

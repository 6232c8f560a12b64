#pragma once
// Builds a labelled triangle mesh from boxes, cylinders, zig-zag panels and holed planar regions.
// Every vertex and every triangle carries the NYU40 id and the instance id current when added;
// parts never share vertices, so per-vertex labels are exact.

#include <Eigen/Geometry>
#include <functional>
#include <vector>

#include "utto/core/types.hpp"

namespace utto::synth {

/// An axis-aligned rectangle [s0, s1] x [t0, t1] in a planar region's 2-D coordinates.
struct Rect2 {
    double s0 = 0, t0 = 0, s1 = 0, t1 = 0;
};

class MeshBuilder {
  public:
    /// `max_edge` (metres, > 0) bounds the edge length of grid-subdivided faces.
    explicit MeshBuilder(double max_edge = 0.1);

    /// Label and instance given to everything added from now on.
    void SetLabel(int nyu40, int instance) {
        label_ = nyu40;
        instance_ = instance;
    }
    /// Local-to-world frame applied to everything added from now on (identity by default).
    void SetFrame(const Eigen::Isometry3d& frame) { frame_ = frame; }
    /// The current local-to-world frame.
    [[nodiscard]] const Eigen::Isometry3d& frame() const { return frame_; }

    /// Grid-subdivided parallelogram o + a*u + b*v (a, b in [0, 1]); faces point along `normal`.
    void AddQuad(const Eigen::Vector3d& o, const Eigen::Vector3d& u, const Eigen::Vector3d& v,
                 const Eigen::Vector3d& normal);
    /// Box [lo, hi] in the current frame with outward faces; `bottom` = false omits the -z face.
    void AddBox(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, bool bottom = true);
    /// Vertical cylinder around (x, y) from z0 to z1 with `segments` sides and both caps.
    void AddCylinder(double x, double y, double radius, double z0, double z1, int segments = 16);
    /// Vertical zig-zag panel (curtain) across x in [x0, x1] at depth y, folds of `amplitude`.
    void AddZigZag(double x0, double x1, double y, double z0, double z1, int folds,
                   double amplitude);
    /// Planar region o + s*u + t*v over the grid of `s_breaks` x `t_breaks` (sorted), keeping the
    /// cells whose centre satisfies `inside` and is in no hole; faces point along `normal`.
    void AddRegion(const Eigen::Vector3d& o, const Eigen::Vector3d& u, const Eigen::Vector3d& v,
                   std::vector<double> s_breaks, std::vector<double> t_breaks,
                   const std::function<bool(double, double)>& inside,
                   const std::vector<Rect2>& holes, const Eigen::Vector3d& normal);

    /// Number of vertices so far.
    [[nodiscard]] int64_t NumVertices() const { return static_cast<int64_t>(positions_.size()); }
    /// The mesh with per-vertex and per-face scalars "label" and "instance" and vertex normals.
    [[nodiscard]] core::Scene Build() const;

  private:
    int AddVertex(const Eigen::Vector3d& local, const Eigen::Vector3d& local_normal);
    void AddTriangle(int a, int b, int c);
    [[nodiscard]] std::vector<double> Subdivide(std::vector<double> breaks) const;

    double max_edge_;
    int label_ = 0;
    int instance_ = 0;
    Eigen::Isometry3d frame_ = Eigen::Isometry3d::Identity();
    std::vector<Eigen::Vector3f> positions_, normals_;
    std::vector<int> vertex_label_, vertex_instance_;
    std::vector<Eigen::Vector3i> faces_;
    std::vector<int> face_label_, face_instance_;
};

}  // namespace utto::synth

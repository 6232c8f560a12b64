#include "utto/synth/mesh_builder.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "utto/core/error.hpp"

namespace utto::synth {

MeshBuilder::MeshBuilder(double max_edge) : max_edge_(max_edge) {
    if (!(max_edge > 0.0))
        throw core::ConfigError("room.max_edge_m = " + std::to_string(max_edge) + ": must be > 0");
}

int MeshBuilder::AddVertex(const Eigen::Vector3d& local, const Eigen::Vector3d& local_normal) {
    positions_.push_back((frame_ * local).cast<float>());
    normals_.push_back((frame_.linear() * local_normal).normalized().cast<float>());
    vertex_label_.push_back(label_);
    vertex_instance_.push_back(instance_);
    return static_cast<int>(positions_.size()) - 1;
}

void MeshBuilder::AddTriangle(int a, int b, int c) {
    faces_.emplace_back(a, b, c);
    face_label_.push_back(label_);
    face_instance_.push_back(instance_);
}

std::vector<double> MeshBuilder::Subdivide(std::vector<double> breaks) const {
    std::sort(breaks.begin(), breaks.end());
    breaks.erase(std::unique(breaks.begin(), breaks.end(),
                             [](double a, double b) { return std::abs(a - b) < 1e-9; }),
                 breaks.end());
    std::vector<double> out;
    for (size_t i = 0; i + 1 < breaks.size(); ++i) {
        const double len = breaks[i + 1] - breaks[i];
        const int n = std::max(1, static_cast<int>(std::ceil(len / max_edge_ - 1e-9)));
        for (int k = 0; k < n; ++k) out.push_back(breaks[i] + len * k / n);
    }
    if (!breaks.empty()) out.push_back(breaks.back());
    return out;
}

void MeshBuilder::AddRegion(const Eigen::Vector3d& o, const Eigen::Vector3d& u,
                            const Eigen::Vector3d& v, std::vector<double> s_breaks,
                            std::vector<double> t_breaks,
                            const std::function<bool(double, double)>& inside,
                            const std::vector<Rect2>& holes, const Eigen::Vector3d& normal) {
    for (const Rect2& h : holes) {
        s_breaks.push_back(h.s0);
        s_breaks.push_back(h.s1);
        t_breaks.push_back(h.t0);
        t_breaks.push_back(h.t1);
    }
    const std::vector<double> s = Subdivide(std::move(s_breaks));
    const std::vector<double> t = Subdivide(std::move(t_breaks));
    if (s.size() < 2 || t.size() < 2) return;
    const bool flip = u.cross(v).dot(normal) < 0.0;
    const size_t ns = s.size();
    std::vector<int> index(ns * t.size(), -1);
    auto vertex = [&](size_t i, size_t j) {
        int& id = index[j * ns + i];
        if (id < 0) id = AddVertex(o + s[i] * u + t[j] * v, normal);
        return id;
    };
    for (size_t j = 0; j + 1 < t.size(); ++j) {
        for (size_t i = 0; i + 1 < ns; ++i) {
            const double cs = 0.5 * (s[i] + s[i + 1]);
            const double ct = 0.5 * (t[j] + t[j + 1]);
            if (inside && !inside(cs, ct)) continue;
            const bool in_hole = std::any_of(holes.begin(), holes.end(), [&](const Rect2& h) {
                return cs > h.s0 && cs < h.s1 && ct > h.t0 && ct < h.t1;
            });
            if (in_hole) continue;
            const int a = vertex(i, j), b = vertex(i + 1, j), c = vertex(i + 1, j + 1),
                      d = vertex(i, j + 1);
            if (flip) {
                AddTriangle(a, c, b);
                AddTriangle(a, d, c);
            } else {
                AddTriangle(a, b, c);
                AddTriangle(a, c, d);
            }
        }
    }
}

void MeshBuilder::AddQuad(const Eigen::Vector3d& o, const Eigen::Vector3d& u,
                          const Eigen::Vector3d& v, const Eigen::Vector3d& normal) {
    AddRegion(o, u.normalized(), v.normalized(), {0.0, u.norm()}, {0.0, v.norm()}, nullptr, {},
              normal);
}

void MeshBuilder::AddBox(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, bool bottom) {
    const Eigen::Vector3d d = hi - lo;
    const Eigen::Vector3d ex(d.x(), 0, 0), ey(0, d.y(), 0), ez(0, 0, d.z());
    const Eigen::Vector3d X = Eigen::Vector3d::UnitX(), Y = Eigen::Vector3d::UnitY(),
                          Z = Eigen::Vector3d::UnitZ();
    auto quad = [&](const Eigen::Vector3d& o, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                    const Eigen::Vector3d& n) {
        AddRegion(o, a.normalized(), b.normalized(), {0.0, a.norm()}, {0.0, b.norm()}, nullptr, {},
                  n);
    };
    quad(lo, ey, ez, -X);
    quad(lo + ex, ey, ez, X);
    quad(lo, ex, ez, -Y);
    quad(lo + ey, ex, ez, Y);
    if (bottom) quad(lo, ex, ey, -Z);
    quad(lo + ez, ex, ey, Z);
}

void MeshBuilder::AddCylinder(double x, double y, double radius, double z0, double z1,
                              int segments) {
    const double pi2 = 2.0 * std::numbers::pi;
    const int rings = std::max(1, static_cast<int>(std::ceil((z1 - z0) / max_edge_ - 1e-9)));
    std::vector<int> ring_index(static_cast<size_t>(segments * (rings + 1)));
    for (int r = 0; r <= rings; ++r) {
        const double z = z0 + (z1 - z0) * r / rings;
        for (int k = 0; k < segments; ++k) {
            const double a = pi2 * k / segments;
            const Eigen::Vector3d n(std::cos(a), std::sin(a), 0.0);
            ring_index[static_cast<size_t>(r * segments + k)] =
                AddVertex(Eigen::Vector3d(x, y, z) + radius * n, n);
        }
    }
    for (int r = 0; r < rings; ++r) {
        for (int k = 0; k < segments; ++k) {
            const int k1 = (k + 1) % segments;
            const int a = ring_index[static_cast<size_t>(r * segments + k)];
            const int b = ring_index[static_cast<size_t>(r * segments + k1)];
            const int c = ring_index[static_cast<size_t>((r + 1) * segments + k1)];
            const int d = ring_index[static_cast<size_t>((r + 1) * segments + k)];
            AddTriangle(a, b, c);
            AddTriangle(a, c, d);
        }
    }
    for (int cap = 0; cap < 2; ++cap) {
        const double z = cap == 0 ? z0 : z1;
        const Eigen::Vector3d n(0, 0, cap == 0 ? -1.0 : 1.0);
        const int centre = AddVertex(Eigen::Vector3d(x, y, z), n);
        std::vector<int> rim(static_cast<size_t>(segments));
        for (int k = 0; k < segments; ++k) {
            const double a = pi2 * k / segments;
            rim[static_cast<size_t>(k)] = AddVertex(
                Eigen::Vector3d(x + radius * std::cos(a), y + radius * std::sin(a), z), n);
        }
        for (int k = 0; k < segments; ++k) {
            const int a = rim[static_cast<size_t>(k)],
                      b = rim[static_cast<size_t>((k + 1) % segments)];
            if (cap == 0)
                AddTriangle(centre, b, a);
            else
                AddTriangle(centre, a, b);
        }
    }
}

void MeshBuilder::AddZigZag(double x0, double x1, double y, double z0, double z1, int folds,
                            double amplitude) {
    const int n = std::max(1, folds);
    for (int k = 0; k < n; ++k) {
        const double xa = x0 + (x1 - x0) * k / n, xb = x0 + (x1 - x0) * (k + 1) / n;
        const double ya = y + ((k % 2) != 0 ? amplitude : 0.0),
                     yb = y + ((k % 2) != 0 ? 0.0 : amplitude);
        const Eigen::Vector3d o(xa, ya, z0), u(xb - xa, yb - ya, 0.0), v(0, 0, z1 - z0);
        const Eigen::Vector3d normal = Eigen::Vector3d::UnitZ().cross(u).normalized();
        AddRegion(o, u.normalized(), v.normalized(), {0.0, u.norm()}, {0.0, v.norm()}, nullptr, {},
                  normal);
    }
}

core::Scene MeshBuilder::Build() const {
    core::Scene scene;
    const auto nv = static_cast<Eigen::Index>(positions_.size());
    scene.positions.resize(nv, 3);
    scene.normals.resize(nv, 3);
    for (Eigen::Index i = 0; i < nv; ++i) {
        scene.positions.row(i) = positions_[static_cast<size_t>(i)].transpose();
        scene.normals.row(i) = normals_[static_cast<size_t>(i)].transpose();
    }
    scene.faces.resize(static_cast<Eigen::Index>(faces_.size()), 3);
    for (size_t f = 0; f < faces_.size(); ++f)
        scene.faces.row(static_cast<Eigen::Index>(f)) = faces_[f].transpose();
    scene.scalars["label"].assign(vertex_label_.begin(), vertex_label_.end());
    scene.scalars["instance"].assign(vertex_instance_.begin(), vertex_instance_.end());
    scene.face_scalars["label"].assign(face_label_.begin(), face_label_.end());
    scene.face_scalars["instance"].assign(face_instance_.begin(), face_instance_.end());
    return scene;
}

}  // namespace utto::synth

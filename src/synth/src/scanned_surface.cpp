#include "utto/synth/scanned_surface.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "utto/core/error.hpp"
#include "utto/render/depth_renderer.hpp"

namespace utto::synth {

void ScannedOptions::Validate() const {
    auto fail = [](const char* f, double v, const char* b) {
        throw core::ConfigError(std::string("scanned.") + f + " = " + std::to_string(v) + ": " + b);
    };
    if (!(max_edge_m > 0.0)) fail("max_edge_m", max_edge_m, "must be > 0");
    if (!(min_depth_m >= 0.0)) fail("min_depth_m", min_depth_m, "must be >= 0");
    if (!(max_depth_m > min_depth_m)) fail("max_depth_m", max_depth_m, "must be > min_depth_m");
    if (!(max_incidence_deg > 0.0 && max_incidence_deg <= 90.0))
        fail("max_incidence_deg", max_incidence_deg, "must be in (0, 90]");
    if (!(occlusion_tolerance_m > 0.0))
        fail("occlusion_tolerance_m", occlusion_tolerance_m, "must be > 0");
    if (render_width < 8) fail("render_width", render_width, "must be >= 8");
}

namespace {

// One piece of a split face: its parent and the barycentric coordinates of its corners.
struct Piece {
    Eigen::Index face;
    Eigen::Vector3d bary[3];
};

std::vector<Piece> Split(const core::Scene& mesh, double max_edge) {
    std::vector<Piece> pieces;
    for (Eigen::Index f = 0; f < mesh.faces.rows(); ++f) {
        const Eigen::Vector3f a = mesh.positions.row(mesh.faces(f, 0)),
                              b = mesh.positions.row(mesh.faces(f, 1)),
                              c = mesh.positions.row(mesh.faces(f, 2));
        const double longest = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
        const int n = std::max(1, static_cast<int>(std::ceil(longest / max_edge)));
        // The n^2 triangles of the regular split: (i, j) grid points at bary (i/n, j/n, 1 - ...).
        auto at = [n](int i, int j) {
            return Eigen::Vector3d(static_cast<double>(n - i - j) / n, static_cast<double>(i) / n,
                                   static_cast<double>(j) / n);
        };
        for (int i = 0; i < n; ++i) {
            for (int j = 0; i + j < n; ++j) {
                pieces.push_back({f, {at(i, j), at(i + 1, j), at(i, j + 1)}});
                if (i + j + 2 <= n)
                    pieces.push_back({f, {at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)}});
            }
        }
    }
    return pieces;
}

}  // namespace

core::Scene ScannedSurface(const core::Scene& mesh, const std::vector<Eigen::Isometry3d>& poses,
                           const render::PinholeIntrinsics& camera, const ScannedOptions& options) {
    options.Validate();
    camera.Validate();
    if (!mesh.HasFaces()) throw core::Error("ScannedSurface: the mesh has no faces");
    const std::vector<Piece> pieces = Split(mesh, options.max_edge_m);
    auto corner = [&](Eigen::Index f, int k) -> Eigen::Vector3d {
        return mesh.positions.row(mesh.faces(f, k)).cast<double>().transpose();
    };
    auto point = [&](const Piece& p, const Eigen::Vector3d& w) {
        return Eigen::Vector3d(w(0) * corner(p.face, 0) + w(1) * corner(p.face, 1) +
                               w(2) * corner(p.face, 2));
    };
    std::vector<Eigen::Vector3d> centre(pieces.size()), normal(pieces.size());
    for (size_t i = 0; i < pieces.size(); ++i) {
        const Piece& p = pieces[i];
        centre[i] = point(p, (p.bary[0] + p.bary[1] + p.bary[2]) / 3.0);
        normal[i] = (corner(p.face, 1) - corner(p.face, 0))
                        .cross(corner(p.face, 2) - corner(p.face, 0))
                        .normalized();
    }
    const int w = options.render_width;
    const int h = std::max(
        1, static_cast<int>(std::lround(static_cast<double>(w) * camera.height / camera.width)));
    const render::PinholeIntrinsics k = camera.Resized(w, h);
    const double cos_max = std::cos(options.max_incidence_deg * std::numbers::pi / 180.0);
    const render::DepthRenderer renderer(mesh);
    std::vector<uint8_t> seen(pieces.size(), 0);
    for (const Eigen::Isometry3d& pose : poses) {
        const render::DepthFrame frame =
            renderer.Render(pose, k, options.max_depth_m + options.occlusion_tolerance_m);
        const Eigen::Isometry3d world_to_camera = pose.inverse();
        tbb::parallel_for(size_t{0}, pieces.size(), [&](size_t i) {
            if (seen[i]) return;
            const Eigen::Vector3d q = world_to_camera * centre[i];
            if (!(q.z() >= options.min_depth_m && q.z() <= options.max_depth_m)) return;
            const double u = k.fx * q.x() / q.z() + k.cx, v = k.fy * q.y() / q.z() + k.cy;
            const auto ui = static_cast<int>(std::lround(u)), vi = static_cast<int>(std::lround(v));
            if (ui < 0 || vi < 0 || ui >= w || vi >= h) return;
            const float z = frame.depth[static_cast<size_t>(vi * w + ui)];
            if (!(z > 0.0f) || static_cast<double>(z) < q.z() - options.occlusion_tolerance_m)
                return;
            const Eigen::Vector3d ray = (centre[i] - pose.translation()).normalized();
            if (std::abs(ray.dot(normal[i])) < cos_max) return;
            seen[i] = 1;
        });
    }
    size_t kept = 0;
    for (uint8_t s : seen) kept += s;
    core::Scene out;
    out.positions.resize(static_cast<Eigen::Index>(3 * kept), 3);
    const bool normals = mesh.HasNormals();
    if (normals) out.normals.resize(static_cast<Eigen::Index>(3 * kept), 3);
    out.faces.resize(static_cast<Eigen::Index>(kept), 3);
    for (const auto& [name, values] : mesh.scalars) out.scalars[name].resize(3 * kept);
    for (const auto& [name, values] : mesh.face_scalars) out.face_scalars[name].resize(kept);
    size_t o = 0;
    for (size_t i = 0; i < pieces.size(); ++i) {
        if (!seen[i]) continue;
        const Piece& p = pieces[i];
        for (int c = 0; c < 3; ++c) {
            const auto v = static_cast<Eigen::Index>(3 * o + static_cast<size_t>(c));
            const Eigen::Vector3d& b = p.bary[c];
            out.positions.row(v) = point(p, b).cast<float>().transpose();
            if (normals) {
                Eigen::Vector3f n = Eigen::Vector3f::Zero();
                for (int j = 0; j < 3; ++j)
                    n += static_cast<float>(b(j)) *
                         mesh.normals.row(mesh.faces(p.face, j)).transpose();
                out.normals.row(v) = n.normalized().transpose();
            }
            for (const auto& [name, values] : mesh.scalars) {
                const auto fs = mesh.face_scalars.find(name);
                double x = 0.0;
                if (fs != mesh.face_scalars.end()) {
                    x = fs->second[static_cast<size_t>(p.face)];
                } else {
                    for (int j = 0; j < 3; ++j)
                        x += b(j) * values[static_cast<size_t>(mesh.faces(p.face, j))];
                }
                out.scalars[name][static_cast<size_t>(v)] = x;
            }
            out.faces(static_cast<Eigen::Index>(o), c) = static_cast<int>(v);
        }
        for (const auto& [name, values] : mesh.face_scalars)
            out.face_scalars[name][o] = values[static_cast<size_t>(p.face)];
        ++o;
    }
    return out;
}

}  // namespace utto::synth

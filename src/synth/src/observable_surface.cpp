#include "utto/synth/observable_surface.hpp"

#include <tbb/parallel_for.h>

#include <cmath>
#include <numbers>
#include <string>

#include "utto/core/error.hpp"
#include "utto/render/depth_renderer.hpp"

namespace utto::synth {

void ObservableOptions::Validate() const {
    if (!(clearance_m > 0.0))
        throw core::ConfigError("observable.clearance_m = " + std::to_string(clearance_m) +
                                ": must be > 0");
    if (!(max_angle_deg > 0.0 && max_angle_deg < 90.0))
        throw core::ConfigError("observable.max_angle_deg = " + std::to_string(max_angle_deg) +
                                ": must be in (0, 90)");
}

core::Scene ObservableSurface(const Room& room, const ObservableOptions& options,
                              std::vector<int64_t>* kept_faces) {
    options.Validate();
    const core::Scene& mesh = room.mesh;
    if (!mesh.HasFaces()) throw core::Error("ObservableSurface: the room mesh has no faces");
    const render::DepthRenderer renderer(mesh);
    // Directions in the face frame: the normal, then rings at 1/3, 2/3 and 3/3 of the cone.
    std::vector<Eigen::Vector3d> cone{Eigen::Vector3d::UnitZ()};
    for (int ring = 1; ring <= 3; ++ring) {
        const double polar = options.max_angle_deg * std::numbers::pi / 180.0 * ring / 3.0;
        for (int a = 0; a < 8; ++a) {
            const double az = 2.0 * std::numbers::pi * (a + 0.5 * (ring % 2)) / 8.0;
            cone.emplace_back(std::sin(polar) * std::cos(az), std::sin(polar) * std::sin(az),
                              std::cos(polar));
        }
    }
    const double top = room.height - 0.02;
    auto inside_room = [&](const Eigen::Vector3d& p) {
        return p.z() > 0.02 && p.z() < top && InsidePolygon(room.outline, p.x(), p.y());
    };
    // A point shut inside an object (the floor under a cabinet, a box in a box): every
    // horizontal ray and the ray up hit something within `kEnclosed` metres.
    constexpr double kEnclosed = 1.0;
    auto enclosed = [&](const Eigen::Vector3d& p) {
        for (int a = 0; a <= 8; ++a) {
            const double az = 2.0 * std::numbers::pi * a / 8.0;
            const Eigen::Vector3d d = a == 8 ? Eigen::Vector3d::UnitZ()
                                             : Eigen::Vector3d(std::cos(az), std::sin(az), 0.0);
            const double hit = renderer.CastRay(p, d);
            if (hit < 0.0 || hit > kEnclosed) return false;
        }
        return true;
    };
    const Eigen::Index nf = mesh.faces.rows();
    std::vector<uint8_t> keep(static_cast<size_t>(nf), 0);
    tbb::parallel_for(Eigen::Index{0}, nf, [&](Eigen::Index f) {
        const Eigen::Vector3d a = mesh.positions.row(mesh.faces(f, 0)).cast<double>().transpose();
        const Eigen::Vector3d b = mesh.positions.row(mesh.faces(f, 1)).cast<double>().transpose();
        const Eigen::Vector3d c = mesh.positions.row(mesh.faces(f, 2)).cast<double>().transpose();
        const Eigen::Vector3d n = (b - a).cross(c - a).normalized();
        if (!n.allFinite()) return;
        const Eigen::Vector3d t =
            (std::abs(n.z()) < 0.9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX())
                .cross(n)
                .normalized();
        const Eigen::Matrix3d frame = (Eigen::Matrix3d() << t, n.cross(t), n).finished();
        const Eigen::Vector3d points[4] = {(a + b + c) / 3.0, 0.6 * a + 0.2 * b + 0.2 * c,
                                           0.2 * a + 0.6 * b + 0.2 * c,
                                           0.2 * a + 0.2 * b + 0.6 * c};
        for (const Eigen::Vector3d& p : points) {
            const Eigen::Vector3d origin = p + 1e-3 * n;
            for (const Eigen::Vector3d& local : cone) {
                const Eigen::Vector3d d = frame * local;
                const double hit = renderer.CastRay(origin, d);
                const Eigen::Vector3d end = origin + options.clearance_m * d;
                if ((hit < 0.0 || hit >= options.clearance_m) && inside_room(end) &&
                    !enclosed(end)) {
                    keep[static_cast<size_t>(f)] = 1;
                    return;
                }
            }
        }
    });
    std::vector<int64_t> vmap(static_cast<size_t>(mesh.NumVertices()), -1);
    std::vector<int64_t> faces;
    int64_t nv = 0;
    for (Eigen::Index f = 0; f < nf; ++f) {
        if (!keep[static_cast<size_t>(f)]) continue;
        faces.push_back(f);
        for (int k = 0; k < 3; ++k) {
            int64_t& m = vmap[static_cast<size_t>(mesh.faces(f, k))];
            if (m < 0) m = nv++;
        }
    }
    core::Scene out;
    out.positions.resize(nv, 3);
    if (mesh.normals.rows() == mesh.positions.rows()) out.normals.resize(nv, 3);
    for (const auto& [name, values] : mesh.scalars)
        out.scalars[name].resize(static_cast<size_t>(nv));
    for (Eigen::Index v = 0; v < mesh.positions.rows(); ++v) {
        const int64_t m = vmap[static_cast<size_t>(v)];
        if (m < 0) continue;
        out.positions.row(m) = mesh.positions.row(v);
        if (out.normals.rows() > 0) out.normals.row(m) = mesh.normals.row(v);
        for (const auto& [name, values] : mesh.scalars)
            out.scalars[name][static_cast<size_t>(m)] = values[static_cast<size_t>(v)];
    }
    out.faces.resize(static_cast<Eigen::Index>(faces.size()), 3);
    for (const auto& [name, values] : mesh.face_scalars)
        out.face_scalars[name].resize(faces.size());
    for (size_t i = 0; i < faces.size(); ++i) {
        const Eigen::Index f = faces[i];
        for (int k = 0; k < 3; ++k)
            out.faces(static_cast<Eigen::Index>(i), k) =
                static_cast<int>(vmap[static_cast<size_t>(mesh.faces(f, k))]);
        for (const auto& [name, values] : mesh.face_scalars)
            out.face_scalars[name][i] = values[static_cast<size_t>(f)];
    }
    if (kept_faces) *kept_faces = std::move(faces);
    return out;
}

}  // namespace utto::synth

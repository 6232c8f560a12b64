#include "utto/recon/mesh_cleanup.hpp"

#include <algorithm>
#include <numeric>
#include <vector>

namespace utto::recon {
namespace {

int32_t Find(std::vector<int32_t>& parent, int32_t x) {
    while (parent[static_cast<size_t>(x)] != x) {
        parent[static_cast<size_t>(x)] =
            parent[static_cast<size_t>(parent[static_cast<size_t>(x)])];
        x = parent[static_cast<size_t>(x)];
    }
    return x;
}

}  // namespace

ComponentSummary RemoveSmallComponents(core::Scene& mesh, int64_t min_triangles) {
    ComponentSummary summary;
    const auto nv = static_cast<size_t>(mesh.positions.rows());
    const Eigen::Index nf = mesh.faces.rows();
    std::vector<int32_t> parent(nv);
    std::iota(parent.begin(), parent.end(), 0);
    for (Eigen::Index f = 0; f < nf; ++f)
        for (int c = 1; c < 3; ++c) {
            const int32_t a = Find(parent, mesh.faces(f, 0)), b = Find(parent, mesh.faces(f, c));
            if (a != b) parent[static_cast<size_t>(std::max(a, b))] = std::min(a, b);
        }
    std::vector<int64_t> count(nv, 0);
    for (Eigen::Index f = 0; f < nf; ++f)
        ++count[static_cast<size_t>(Find(parent, mesh.faces(f, 0)))];
    for (size_t v = 0; v < nv; ++v)
        if (parent[v] == static_cast<int32_t>(v) && count[v] > 0 && count[v] < min_triangles) {
            ++summary.components_dropped;
            summary.triangles_dropped += count[v];
        }
    std::vector<int32_t> remap(nv, -1);
    core::Faces3i faces(nf, 3);
    Eigen::Index kept = 0;
    int32_t next = 0;
    std::vector<int32_t> order;
    for (Eigen::Index f = 0; f < nf; ++f) {
        if (count[static_cast<size_t>(Find(parent, mesh.faces(f, 0)))] < min_triangles) continue;
        for (int c = 0; c < 3; ++c) {
            const auto v = static_cast<size_t>(mesh.faces(f, c));
            if (remap[v] < 0) {
                remap[v] = next++;
                order.push_back(static_cast<int32_t>(v));
            }
            faces(kept, c) = remap[v];
        }
        ++kept;
    }
    faces.conservativeResize(kept, 3);
    // Keep vertex order: renumber in original order rather than first use.
    std::vector<int32_t> sorted(order);
    std::sort(sorted.begin(), sorted.end());
    std::vector<int32_t> final_index(nv, -1);
    for (size_t i = 0; i < sorted.size(); ++i)
        final_index[static_cast<size_t>(sorted[i])] = static_cast<int32_t>(i);
    for (Eigen::Index f = 0; f < kept; ++f)
        for (int c = 0; c < 3; ++c)
            faces(f, c) = final_index[static_cast<size_t>(order[static_cast<size_t>(faces(f, c))])];
    core::Points3f pos(static_cast<Eigen::Index>(sorted.size()), 3);
    core::Points3f nrm(mesh.HasNormals() ? pos.rows() : 0, 3);
    for (size_t i = 0; i < sorted.size(); ++i) {
        pos.row(static_cast<Eigen::Index>(i)) = mesh.positions.row(sorted[i]);
        if (nrm.rows() > 0) nrm.row(static_cast<Eigen::Index>(i)) = mesh.normals.row(sorted[i]);
    }
    for (auto& [name, values] : mesh.scalars) {
        std::vector<double> out(sorted.size());
        for (size_t i = 0; i < sorted.size(); ++i) out[i] = values[static_cast<size_t>(sorted[i])];
        values = std::move(out);
    }
    summary.vertices_dropped = static_cast<int64_t>(nv - sorted.size());
    mesh.positions = std::move(pos);
    mesh.normals = std::move(nrm);
    mesh.faces = std::move(faces);
    return summary;
}

void TransformPoints(core::Points3f& points, const Eigen::Isometry3d& transform) {
    const Eigen::Matrix3f r = transform.linear().cast<float>();
    const Eigen::Vector3f t = transform.translation().cast<float>();
    for (Eigen::Index v = 0; v < points.rows(); ++v)
        points.row(v) = (r * points.row(v).transpose() + t).transpose();
}

void TransformRigid(core::Scene& mesh, const Eigen::Isometry3d& transform) {
    TransformPoints(mesh.positions, transform);
    if (!mesh.HasNormals()) return;
    const Eigen::Matrix3f r = transform.linear().cast<float>();
    for (Eigen::Index v = 0; v < mesh.normals.rows(); ++v)
        mesh.normals.row(v) = (r * mesh.normals.row(v).transpose()).transpose();
}

}  // namespace utto::recon

#include "utto/recon/raycast.hpp"

#include <tbb/parallel_for.h>

#include <cmath>
#include <limits>

namespace utto::recon {
namespace {

inline int FloorDiv8(int a) { return a >> 3; }  // arithmetic shift: floor division by 8

/// Voxel lookups along one ray, remembering the last block found.
class VoxelReader {
  public:
    explicit VoxelReader(const TsdfVolume& volume) : volume_(volume) {}

    const TsdfVoxel* Get(int i, int j, int k) {
        const Eigen::Vector3i key(FloorDiv8(i), FloorDiv8(j), FloorDiv8(k));
        if (key != key_) {
            key_ = key;
            const int64_t b = volume_.FindBlock(key);
            block_ = b < 0 ? nullptr : volume_.BlockVoxels(static_cast<size_t>(b));
        }
        if (!block_) return nullptr;
        return block_ + (((k & 7) * 8 + (j & 7)) * 8 + (i & 7));
    }

    /// Normalised tsdf at the voxel containing p (grid units); false when unobserved.
    bool Nearest(const Eigen::Vector3f& g, float& f) {
        const TsdfVoxel* v =
            Get(static_cast<int>(std::floor(g.x())), static_cast<int>(std::floor(g.y())),
                static_cast<int>(std::floor(g.z())));
        if (!v || v->weight <= 0) return false;
        f = v->tsdf;
        return true;
    }

    /// Trilinear normalised tsdf at grid point g (voxel centres at integer + 0.5).
    bool Trilinear(const Eigen::Vector3f& g, float& f) {
        const Eigen::Vector3f h = g - Eigen::Vector3f::Constant(0.5f);
        const Eigen::Vector3f f0 = h.array().floor();
        const int i = static_cast<int>(f0.x()), j = static_cast<int>(f0.y()),
                  k = static_cast<int>(f0.z());
        const Eigen::Vector3f w = h - f0;
        // The 8 corners lie in one block unless a corner index ends one (1 in 8 per axis): then
        // one look-up finds them all, by their offsets inside the block.
        const TsdfVoxel* base =
            (i & 7) != 7 && (j & 7) != 7 && (k & 7) != 7 ? Get(i, j, k) : nullptr;
        float acc = 0;
        for (int c = 0; c < 8; ++c) {
            const int dx = c & 1, dy = (c >> 1) & 1, dz = (c >> 2) & 1;
            const TsdfVoxel* v =
                base ? base + ((dz * 8 + dy) * 8 + dx) : Get(i + dx, j + dy, k + dz);
            if (!v || v->weight <= 0) return false;
            acc += (dx ? w.x() : 1 - w.x()) * (dy ? w.y() : 1 - w.y()) * (dz ? w.z() : 1 - w.z()) *
                   v->tsdf;
        }
        f = acc;
        return true;
    }

  private:
    const TsdfVolume& volume_;
    Eigen::Vector3i key_{std::numeric_limits<int>::min(), 0, 0};
    const TsdfVoxel* block_ = nullptr;
};

}  // namespace

SurfaceMap RaycastSeeded(const TsdfVolume& volume, const Intrinsics& k,
                         const Eigen::Isometry3d& pose, const DepthImage& seed) {
    SurfaceMap map;
    map.width = seed.width;
    map.height = seed.height;
    const float nan = std::numeric_limits<float>::quiet_NaN();
    map.vertices.assign(static_cast<size_t>(map.width) * map.height,
                        Eigen::Vector3f::Constant(nan));
    map.normals.assign(map.vertices.size(), Eigen::Vector3f::Constant(nan));
    map.smooth_normals = map.normals;
    const float inv_vs = static_cast<float>(1.0 / volume.config().voxel_size);
    const float tau = static_cast<float>(volume.config().Truncation());
    const float min_step = 0.5f * static_cast<float>(volume.config().voxel_size);
    const Eigen::Matrix3f r = pose.linear().cast<float>();
    const Eigen::Vector3f o = pose.translation().cast<float>();
    const float fx = static_cast<float>(k.fx), fy = static_cast<float>(k.fy);
    const float cx = static_cast<float>(k.cx), cy = static_cast<float>(k.cy);
    tbb::parallel_for(
        tbb::blocked_range<int>(0, map.height, 4), [&](const tbb::blocked_range<int>& rows) {
            VoxelReader reader(volume);
            for (int v = rows.begin(); v != rows.end(); ++v) {
                for (int u = 0; u < map.width; ++u) {
                    const float d = seed.At(u, v);
                    if (d <= 0) continue;
                    // Ray parametrised by camera depth z: point = o + z * dir (dir has unit z).
                    const Eigen::Vector3f dir =
                        r * Eigen::Vector3f((u - cx) / fx, (v - cy) / fy, 1.0f);
                    const Eigen::Vector3f og = o * inv_vs, dg = dir * inv_vs;
                    float z = std::max(0.05f, d - 1.2f * tau);
                    const float z_end = d + 1.5f * tau;
                    float z_prev = -1, f_prev = 0;
                    bool hit = false;
                    while (z <= z_end) {
                        float f;
                        if (!reader.Nearest(og + dg * z, f)) {
                            z_prev = -1;
                            z += min_step;
                            continue;
                        }
                        if (z_prev > 0 && f_prev > 0 && f < 0) {
                            hit = true;
                            break;
                        }
                        if (z_prev > 0 && f_prev < 0 && f > 0) break;  // seen from behind
                        z_prev = z;
                        f_prev = f;
                        z += std::max(min_step, f * tau * 0.8f);
                    }
                    if (!hit) continue;
                    float fa, fb;
                    float zs;
                    if (reader.Trilinear(og + dg * z_prev, fa) &&
                        reader.Trilinear(og + dg * z, fb) && fa > 0 && fb < 0)
                        zs = z_prev + (z - z_prev) * fa / (fa - fb);
                    else
                        zs = 0.5f * (z_prev + z);
                    const size_t i = static_cast<size_t>(v) * map.width + u;
                    const Eigen::Vector3f vertex = o + dir * zs;
                    map.vertices[i] = vertex;
                    // The normal from the TSDF's gradient (central differences of trilinear samples
                    // one voxel apart): it averages every frame fused there, where the vertex map's
                    // own differences see the latest frames' disparity-quantisation steps. ICP's
                    // residuals keep the map's normals (sharper at edges and corners); its
                    // degeneracy test uses these, on which a wall-and-floor slide looks as free as
                    // it is.
                    const Eigen::Vector3f gp = og + dg * zs;
                    float gx0, gx1, gy0, gy1, gz0, gz1;
                    if (reader.Trilinear(gp - Eigen::Vector3f::UnitX(), gx0) &&
                        reader.Trilinear(gp + Eigen::Vector3f::UnitX(), gx1) &&
                        reader.Trilinear(gp - Eigen::Vector3f::UnitY(), gy0) &&
                        reader.Trilinear(gp + Eigen::Vector3f::UnitY(), gy1) &&
                        reader.Trilinear(gp - Eigen::Vector3f::UnitZ(), gz0) &&
                        reader.Trilinear(gp + Eigen::Vector3f::UnitZ(), gz1)) {
                        const Eigen::Vector3f grad(gx1 - gx0, gy1 - gy0, gz1 - gz0);
                        const float len = grad.norm();
                        if (len > 0)
                            map.smooth_normals[i] = (grad.dot(o - vertex) < 0 ? -grad : grad) / len;
                    }
                }
            }
        });
    ComputeNormals(map, o);
    // Smooth normals (for ICP's degeneracy test): the gradient's where it exists, else the map's
    // (invalid where the map's normal is).
    for (size_t i = 0; i < map.normals.size(); ++i)
        if (std::isnan(map.normals[i].x()) || std::isnan(map.smooth_normals[i].x()))
            map.smooth_normals[i] = map.normals[i];
    return map;
}

}  // namespace utto::recon

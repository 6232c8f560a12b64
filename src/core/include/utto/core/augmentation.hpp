#pragma once
// Label-preserving test-time augmentations: yaw about gravity, isotropic scale, mirror (METHOD
// §2.1).

#include <Eigen/Geometry>
#include <cstdint>
#include <nlohmann/json_fwd.hpp>
#include <vector>

#include "utto/core/types.hpp"

namespace utto::core {

/// One augmentation a_m: p' = c + s * Rz(yaw) * F * (p - c), F = diag(-1, 1, 1) when flipped.
struct Augmentation {
    double yaw = 0.0;     ///< radians, rotation about +Z
    double scale = 1.0;   ///< isotropic scale
    bool flip_x = false;  ///< mirror x before rotating (a flip about y composes from this and yaw)
    Eigen::Vector3d center = Eigen::Vector3d::Zero();  ///< fixed point of the map

    /// The 4x4 homogeneous matrix of the map.
    [[nodiscard]] Eigen::Matrix4d Matrix() const;
    /// The 3x3 linear part s * Rz(yaw) * F.
    [[nodiscard]] Eigen::Matrix3d Linear() const;
    /// True when the map reverses orientation (a mirror), so triangle winding must be reversed.
    [[nodiscard]] bool Mirrors() const { return flip_x; }
};

struct TtaPlanOptions {
    int views = 8;            ///< M, the number of augmentations, identity first
    uint64_t seed = 0;        ///< seeds the yaw jitter and the scales
    double scale_min = 0.9;   ///< smallest isotropic scale
    double scale_max = 1.1;   ///< largest isotropic scale
    bool flips = true;        ///< mirror every second view
    double yaw_jitter = 0.5;  ///< jitter of each yaw as a fraction of the spacing 2*pi/M

    /// Throws ConfigError naming the field and the violated bound.
    void Validate() const;
    /// The fields under their names, for run records.
    [[nodiscard]] nlohmann::json ToJson() const;
};

/// The deterministic set of M augmentations about `center`: view 0 is the identity; view m has
/// yaw 2*pi*m/M plus a seeded jitter, a seeded scale in [scale_min, scale_max], and is mirrored
/// when m is odd. The same options give the same plan on every platform (own PRNG, no <random>).
std::vector<Augmentation> MakeTtaPlan(const TtaPlanOptions& options, const Eigen::Vector3d& center);

/// The fixed point used by plans for `scene`: the centre of its x-y bounding box at z = 0, so
/// yaw rotates about a vertical axis through the room and scaling keeps the floor at z = 0.
Eigen::Vector3d PlanCenter(const Points3f& positions);

/// Applies an augmentation to the geometry: positions, unit normals (transformed by the
/// rotation and mirror) and faces (winding reversed for mirrors). Scalars and colours are dropped.
Scene ApplyAugmentation(const Scene& scene, const Augmentation& a);

}  // namespace utto::core

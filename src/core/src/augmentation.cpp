#include "utto/core/augmentation.hpp"

#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>

#include "utto/core/error.hpp"
#include "utto/core/random.hpp"

namespace utto::core {
Eigen::Matrix3d Augmentation::Linear() const {
    Eigen::Matrix3d f = Eigen::Matrix3d::Identity();
    if (flip_x) f(0, 0) = -1.0;
    return scale * Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * f;
}

Eigen::Matrix4d Augmentation::Matrix() const {
    Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
    const Eigen::Matrix3d a = Linear();
    m.topLeftCorner<3, 3>() = a;
    m.topRightCorner<3, 1>() = center - a * center;
    return m;
}

void TtaPlanOptions::Validate() const {
    if (views < 1) throw ConfigError("tta.views = " + std::to_string(views) + ": must be >= 1");
    if (!(scale_min > 0.0))
        throw ConfigError("tta.scale_min = " + std::to_string(scale_min) + ": must be > 0");
    if (!(scale_max >= scale_min)) {
        throw ConfigError("tta.scale_max = " + std::to_string(scale_max) +
                          ": must be >= tta.scale_min");
    }
    if (!(yaw_jitter >= 0.0 && yaw_jitter <= 1.0)) {
        throw ConfigError("tta.yaw_jitter = " + std::to_string(yaw_jitter) + ": must be in [0, 1]");
    }
}

nlohmann::json TtaPlanOptions::ToJson() const {
    return {{"views", views},           {"seed", seed},
            {"scale_min", scale_min},   {"scale_max", scale_max},
            {"yaw_jitter", yaw_jitter}, {"flips", flips}};
}

std::vector<Augmentation> MakeTtaPlan(const TtaPlanOptions& options,
                                      const Eigen::Vector3d& center) {
    options.Validate();
    std::vector<Augmentation> plan(static_cast<size_t>(options.views));
    Rng rng(options.seed ^ 0x5554544F504C414Eull);  // "UTTOPLAN"
    const double spacing = 2.0 * std::numbers::pi / options.views;
    for (int m = 0; m < options.views; ++m) {
        Augmentation& a = plan[static_cast<size_t>(m)];
        a.center = center;
        const double u_yaw = rng.Unit();
        const double u_scale = rng.Unit();
        if (m == 0) continue;  // identity first
        a.yaw = spacing * m + options.yaw_jitter * spacing * (u_yaw - 0.5);
        a.scale = options.scale_min + (options.scale_max - options.scale_min) * u_scale;
        a.flip_x = options.flips && (m % 2 == 1);
    }
    return plan;
}

Eigen::Vector3d PlanCenter(const Points3f& positions) {
    if (positions.rows() == 0) return Eigen::Vector3d::Zero();
    const Eigen::Vector3f lo = positions.colwise().minCoeff(), hi = positions.colwise().maxCoeff();
    return {0.5 * (double{lo.x()} + double{hi.x()}), 0.5 * (double{lo.y()} + double{hi.y()}), 0.0};
}

Scene ApplyAugmentation(const Scene& scene, const Augmentation& a) {
    Scene out;
    const Eigen::Matrix3f lin = a.Linear().cast<float>();
    const Eigen::Vector3f t = (a.center - a.Linear() * a.center).cast<float>();
    out.positions = (scene.positions * lin.transpose()).rowwise() + t.transpose();
    if (scene.HasNormals()) {
        // Normals transform by the inverse transpose; for s*R*F that is R*F / s, renormalised.
        const Eigen::Matrix3f rot = (lin / static_cast<float>(a.scale));
        out.normals = scene.normals * rot.transpose();
    }
    out.faces = scene.faces;
    if (a.Mirrors() && out.HasFaces()) out.faces.col(1).swap(out.faces.col(2));
    return out;
}

}  // namespace utto::core

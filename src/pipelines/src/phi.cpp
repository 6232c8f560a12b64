#include "utto/pipelines/phi.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <nlohmann/json.hpp>
#include <numbers>

#include "utto/core/error.hpp"
#include "utto/core/knn.hpp"
#include "utto/core/stopwatch.hpp"
#include "utto/models/colormap.hpp"
#include "utto/render/depth_renderer.hpp"

namespace utto::pipelines {
namespace {

void Require(bool ok, const std::string& field, double value, const std::string& bound) {
    if (!ok)
        throw core::ConfigError("phi: " + field + " = " + std::to_string(value) + ": " + bound);
}

/// Median distance of a vertex to its nearest other vertex, over an evenly strided sample.
double MedianSpacing(const core::Scene& scene, const core::KdTree& tree) {
    const int64_t n = scene.NumVertices();
    if (n < 2) return 0.05;
    const int64_t step = std::max<int64_t>(1, n / 2000);
    std::vector<float> d;
    for (int64_t i = 0; i < n; i += step) {
        int32_t idx[2];
        float sq[2];
        if (tree.Knn(scene.positions.row(i).data(), 2, idx, sq) == 2) d.push_back(std::sqrt(sq[1]));
    }
    std::nth_element(d.begin(), d.begin() + static_cast<int64_t>(d.size() / 2), d.end());
    return std::max(1e-4, static_cast<double>(d[d.size() / 2]));
}

/// Default disc radius in median neighbour spacings: discs of one spacing leave holes between
/// randomly spaced points, and the image encoder reads them as texture (on the validation rooms'
/// vertices as point clouds, 1.5 beat 1 and 2).
constexpr double kSplatSpacings = 1.5;

/// Z-buffer of points splatted as camera-facing discs of `radius` metres.
std::vector<float> SplatPoints(const core::Scene& scene, const PhiOptions& o,
                               const Eigen::Isometry3d& pose, double radius) {
    const render::PinholeIntrinsics k = o.Intrinsics();
    std::vector<float> depth(static_cast<size_t>(k.width) * k.height, 0.0f);
    const Eigen::Isometry3f world_to_camera = pose.inverse().cast<float>();
    const float max_px = 0.25f * static_cast<float>(std::max(k.width, k.height));
    for (int64_t i = 0; i < scene.NumVertices(); ++i) {
        const Eigen::Vector3f q =
            world_to_camera * Eigen::Vector3f(scene.positions.row(i).transpose());
        if (q.z() <= 1e-3f || q.z() > o.max_depth_m) continue;
        const float u = static_cast<float>(k.fx) * q.x() / q.z() + static_cast<float>(k.cx);
        const float v = static_cast<float>(k.fy) * q.y() / q.z() + static_cast<float>(k.cy);
        const float r = std::min(max_px, static_cast<float>(k.fx * radius) / q.z());
        const int c0 = std::max(0, static_cast<int>(std::ceil(u - r)));
        const int c1 = std::min(k.width - 1, static_cast<int>(std::floor(u + r)));
        const int r0 = std::max(0, static_cast<int>(std::ceil(v - r)));
        const int r1 = std::min(k.height - 1, static_cast<int>(std::floor(v + r)));
        for (int row = r0; row <= r1; ++row) {
            for (int col = c0; col <= c1; ++col) {
                const float du = static_cast<float>(col) - u;
                const float dv = static_cast<float>(row) - v;
                if (du * du + dv * dv > r * r) continue;
                float& d = depth[static_cast<size_t>(row) * k.width + col];
                if (d == 0.0f || q.z() < d) d = q.z();
            }
        }
    }
    return depth;
}

}  // namespace

void PhiOptions::Validate() const {
    Require(views >= 1, "views", views, "must be >= 1");
    Require(width >= 8 && width <= 8192, "width", width, "must be in [8, 8192]");
    Require(height >= 8 && height <= 8192, "height", height, "must be in [8, 8192]");
    Require(hfov_deg > 1.0 && hfov_deg < 170.0, "hfov_deg", hfov_deg, "must be in (1, 170)");
    Require(ring_fraction >= 0.0 && ring_fraction <= 1.0, "ring_fraction", ring_fraction,
            "must be in [0, 1]");
    Require(std::abs(pitch_down_deg) < 89.0, "pitch_down_deg", pitch_down_deg,
            "must be in (-89, 89)");
    Require(std::abs(pitch_up_deg) < 89.0, "pitch_up_deg", pitch_up_deg, "must be in (-89, 89)");
    Require(clearance_m >= 0.0, "clearance_m", clearance_m, "must be >= 0");
    Require(near_m >= 0.0, "near_m", near_m, "must be >= 0");
    Require(far_m > near_m, "far_m", far_m, "must be > near_m");
    Require(max_depth_m > 0.0, "max_depth_m", max_depth_m, "must be > 0");
    Require(depth_tolerance_m >= 0.0, "depth_tolerance_m", depth_tolerance_m, "must be >= 0");
    Require(depth_tolerance_rel >= 0.0, "depth_tolerance_rel", depth_tolerance_rel, "must be >= 0");
    Require(splat_radius_m >= 0.0, "splat_radius_m", splat_radius_m, "must be >= 0");
}

nlohmann::json PhiOptions::ToJson() const {
    return {{"views", views},
            {"width", width},
            {"height", height},
            {"hfov_deg", hfov_deg},
            {"height_m", height_m},
            {"ring_fraction", ring_fraction},
            {"pitch_down_deg", pitch_down_deg},
            {"pitch_up_deg", pitch_up_deg},
            {"clearance_m", clearance_m},
            {"near_m", near_m},
            {"far_m", far_m},
            {"max_depth_m", max_depth_m},
            {"depth_tolerance_m", depth_tolerance_m},
            {"depth_tolerance_rel", depth_tolerance_rel},
            {"splat_radius_m", splat_radius_m}};
}

render::PinholeIntrinsics PhiOptions::Intrinsics() const {
    render::PinholeIntrinsics k;
    k.width = width;
    k.height = height;
    k.fx = 0.5 * width / std::tan(0.5 * hfov_deg * std::numbers::pi / 180.0);
    k.fy = k.fx;
    k.cx = 0.5 * (width - 1);
    k.cy = 0.5 * (height - 1);
    return k;
}

namespace {

std::vector<Eigen::Isometry3d> PlanViews(const core::Scene& scene, const PhiOptions& o,
                                         const render::DepthRenderer* renderer) {
    o.Validate();
    if (scene.NumVertices() == 0) throw core::Error("phi: the scene has no vertices");
    const Eigen::Vector3f lo = scene.positions.colwise().minCoeff();
    const Eigen::Vector3f hi = scene.positions.colwise().maxCoeff();
    const Eigen::Vector3d mean = scene.positions.cast<double>().colwise().mean();
    const Eigen::Vector3d centre(mean.x(), mean.y(),
                                 std::clamp(lo.z() + o.height_m, double(lo.z()), double(hi.z())));
    const double radius = o.ring_fraction * 0.5 * std::min(hi.x() - lo.x(), hi.y() - lo.y());
    const core::KdTree tree(scene.positions.data(), scene.NumVertices(), 3);
    auto clear_of_geometry = [&](const Eigen::Vector3d& p) {
        const Eigen::Vector3f q = p.cast<float>();
        int32_t idx;
        float sq;
        return tree.Knn(q.data(), 1, &idx, &sq) < 1 || std::sqrt(sq) >= o.clearance_m;
    };
    std::vector<Eigen::Isometry3d> poses;
    for (int i = 0; i < o.views; ++i) {
        const double yaw = 2.0 * std::numbers::pi * i / o.views;
        const double pitch =
            (i % 2 == 0 ? -o.pitch_down_deg : o.pitch_up_deg) * std::numbers::pi / 180.0;
        const Eigen::Vector3d dir(std::cos(yaw), std::sin(yaw), 0.0);
        double rho = radius;
        if (renderer) {
            const double t = renderer->CastRay(centre, dir);
            if (t >= 0.0) rho = std::min(rho, std::max(0.0, t - o.clearance_m));
        }
        // Pulled inwards in 5 cm steps until the camera is clear of every vertex.
        while (rho > 0.0 && !clear_of_geometry(centre + rho * dir)) rho = std::max(0.0, rho - 0.05);
        const Eigen::Vector3d forward(std::cos(yaw) * std::cos(pitch),
                                      std::sin(yaw) * std::cos(pitch), std::sin(pitch));
        const Eigen::Vector3d right = forward.cross(Eigen::Vector3d::UnitZ()).normalized();
        const Eigen::Vector3d down = forward.cross(right);
        Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
        pose.linear().col(0) = right;
        pose.linear().col(1) = down;
        pose.linear().col(2) = forward;
        pose.translation() = centre + rho * dir;
        poses.push_back(pose);
    }
    return poses;
}

}  // namespace

std::vector<float> RenderPhiDepth(const core::Scene& scene, const PhiOptions& o,
                                  const Eigen::Isometry3d& pose, double splat_radius_m) {
    o.Validate();
    if (!scene.HasFaces()) return SplatPoints(scene, o, pose, splat_radius_m);
    const render::DepthRenderer renderer(scene);
    return renderer.Render(pose, o.Intrinsics(), o.max_depth_m).depth;
}

namespace {

PhiResult Compute(const core::Scene& scene, const models::ImageEncoder& encoder,
                  const PhiOptions& o, const std::vector<Eigen::Isometry3d>& poses,
                  const render::DepthRenderer* renderer) {
    o.Validate();
    const int64_t n = scene.NumVertices();
    if (n == 0) throw core::Error("phi: the scene has no vertices");
    PhiResult result;
    result.poses = poses;
    const int views = static_cast<int>(poses.size());
    const render::PinholeIntrinsics k = o.Intrinsics();

    core::Stopwatch stage;
    std::vector<std::vector<float>> depth(static_cast<size_t>(views));
    if (scene.HasFaces()) {
        for (int v = 0; v < views; ++v)
            depth[v] = renderer->Render(poses[v], k, o.max_depth_m).depth;
    } else {
        result.splat_radius_m = o.splat_radius_m;
        if (result.splat_radius_m == 0.0) {
            const core::KdTree tree(scene.positions.data(), n, 3);
            result.splat_radius_m = kSplatSpacings * MedianSpacing(scene, tree);
        }
        tbb::parallel_for(0, views, [&](int v) {
            depth[v] = SplatPoints(scene, o, poses[v], result.splat_radius_m);
        });
    }
    result.render_seconds = stage.Seconds();

    stage.Restart();
    std::vector<models::PatchFeatures> features(static_cast<size_t>(views));
    int64_t dim = -1;
    for (int v = 0; v < views; ++v) {
        const models::RgbImage image =
            models::ColorizeDepth(depth[v].data(), k.height, k.width, static_cast<float>(o.near_m),
                                  static_cast<float>(o.far_m));
        features[v] = encoder.Encode(image);
        const models::PatchFeatures& f = features[v];
        if (f.grid_h <= 0 || f.grid_w <= 0 || f.image_h <= 0 || f.image_w <= 0 ||
            f.features.rows() != static_cast<int64_t>(f.grid_h) * f.grid_w ||
            (dim >= 0 && f.features.cols() != dim)) {
            throw core::Error("phi: image encoder " + encoder.Describe() +
                              " returned inconsistent patch features");
        }
        dim = f.features.cols();
    }
    result.encode_seconds = stage.Seconds();

    stage.Restart();
    result.phi.setZero(n, std::max<int64_t>(dim, 0));
    std::vector<int32_t> seen(static_cast<size_t>(n), 0);
    std::vector<Eigen::Isometry3f> world_to_camera;
    world_to_camera.reserve(poses.size());
    for (const auto& p : poses) world_to_camera.push_back(p.inverse().cast<float>());
    std::vector<std::vector<uint8_t>> visible(static_cast<size_t>(views),
                                              std::vector<uint8_t>(n, 0));
    tbb::parallel_for(
        tbb::blocked_range<int64_t>(0, n, 1024), [&](const tbb::blocked_range<int64_t>& r) {
            Eigen::RowVectorXf sample(std::max<int64_t>(dim, 0));
            for (int64_t i = r.begin(); i < r.end(); ++i) {
                const Eigen::Vector3f p = scene.positions.row(i).transpose();
                auto row = result.phi.row(i);
                for (int v = 0; v < views; ++v) {
                    const Eigen::Vector3f q = world_to_camera[v] * p;
                    if (q.z() <= 1e-4f) continue;
                    const double u = k.fx * q.x() / q.z() + k.cx;
                    const double w = k.fy * q.y() / q.z() + k.cy;
                    const long col = std::lround(u);
                    const long rw = std::lround(w);
                    if (col < 0 || rw < 0 || col >= k.width || rw >= k.height) continue;
                    const float tol =
                        static_cast<float>(o.depth_tolerance_m + o.depth_tolerance_rel * q.z());
                    bool ok = false;
                    for (long dr = -1; dr <= 1 && !ok; ++dr) {
                        for (long dc = -1; dc <= 1 && !ok; ++dc) {
                            const long rr = rw + dr;
                            const long cc = col + dc;
                            if (rr < 0 || cc < 0 || rr >= k.height || cc >= k.width) continue;
                            const float d = depth[v][static_cast<size_t>(rr) * k.width + cc];
                            ok = d > 0.0f && std::abs(q.z() - d) <= tol;
                        }
                    }
                    if (!ok) continue;
                    const models::PatchFeatures& f = features[v];
                    f.Sample((w + 0.5) * f.image_h / k.height, (u + 0.5) * f.image_w / k.width,
                             sample);
                    row += sample;
                    ++seen[i];
                    visible[v][i] = 1;
                }
                if (seen[i] > 0) row /= static_cast<float>(seen[i]);
            }
        });
    for (int v = 0; v < views; ++v) {
        int64_t c = 0;
        for (uint8_t b : visible[v]) c += b;
        result.visible_per_view.push_back(c);
    }
    for (int32_t s : seen) result.seen_vertices += s > 0 ? 1 : 0;
    result.backproject_seconds = stage.Seconds();
    return result;
}

}  // namespace

std::vector<Eigen::Isometry3d> PlanPhiViews(const core::Scene& scene, const PhiOptions& o) {
    o.Validate();
    if (!scene.HasFaces()) return PlanViews(scene, o, nullptr);
    const render::DepthRenderer renderer(scene);
    return PlanViews(scene, o, &renderer);
}

PhiResult ComputeVertexFeaturesFromViews(const core::Scene& scene,
                                         const models::ImageEncoder& encoder, const PhiOptions& o,
                                         const std::vector<Eigen::Isometry3d>& poses) {
    o.Validate();
    if (!scene.HasFaces()) return Compute(scene, encoder, o, poses, nullptr);
    const render::DepthRenderer renderer(scene);
    return Compute(scene, encoder, o, poses, &renderer);
}

PhiResult ComputeVertexFeatures(const core::Scene& scene, const models::ImageEncoder& encoder,
                                const PhiOptions& o) {
    o.Validate();
    if (scene.NumVertices() == 0) throw core::Error("phi: the scene has no vertices");
    if (!scene.HasFaces()) return Compute(scene, encoder, o, PlanViews(scene, o, nullptr), nullptr);
    const core::Stopwatch build_clock;
    const render::DepthRenderer renderer(scene);
    const double build = build_clock.Seconds();
    PhiResult r = Compute(scene, encoder, o, PlanViews(scene, o, &renderer), &renderer);
    r.render_seconds += build;  // the Embree scene build counts as rendering
    return r;
}

}  // namespace utto::pipelines

#include "utto/recon/gravity_frame.hpp"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "utto/core/error.hpp"

namespace utto::recon {
namespace {

constexpr double kDeg = M_PI / 180.0;

struct Face {
    Eigen::Vector3d normal;  // unit, unoriented
    Eigen::Vector3d centroid;
    double area;
};

std::vector<Face> Faces(const core::Scene& mesh) {
    std::vector<Face> out;
    out.reserve(static_cast<size_t>(mesh.faces.rows()));
    for (Eigen::Index f = 0; f < mesh.faces.rows(); ++f) {
        const Eigen::Vector3d a = mesh.positions.row(mesh.faces(f, 0)).transpose().cast<double>();
        const Eigen::Vector3d b = mesh.positions.row(mesh.faces(f, 1)).transpose().cast<double>();
        const Eigen::Vector3d c = mesh.positions.row(mesh.faces(f, 2)).transpose().cast<double>();
        const Eigen::Vector3d e = (b - a).cross(c - a);
        const double twice = e.norm();
        if (!(twice > 0)) continue;
        out.push_back({e / twice, (a + b + c) / 3.0, 0.5 * twice});
    }
    return out;
}

// Any unit vector perpendicular to `n`.
Eigen::Vector3d Perpendicular(const Eigen::Vector3d& n) {
    const Eigen::Vector3d helper =
        std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
    return n.cross(helper).normalized();
}

// The dominant normal axis within `cone` of `guess`: the peak of an area histogram of the normals'
// gnomonic projection (1 degree bins, summed over +-2 bins), then mean shift from it with a
// Gaussian kernel of 5 degrees (cut at 15; a flat kernel stalls on the noise of a TSDF floor's
// normals), until it moves under 1e-4 degrees. The shift is not held to the cone: a camera pitched
// 40 degrees down puts the true up at the cone's edge, where the histogram sees only the half of
// the horizontal faces' spread inside it (Replica office0's four frames: 5 degrees off without the
// shift, 0.3 with it).
Eigen::Vector3d DominantAxis(const std::vector<Face>& faces, const Eigen::Vector3d& guess,
                             double cone) {
    const Eigen::Vector3d b1 = Perpendicular(guess), b2 = guess.cross(b1);
    const double bin = std::tan(1.0 * kDeg), cos_cone = std::cos(cone);
    const int half = static_cast<int>(std::ceil(std::tan(cone) / bin)) + 1, side = 2 * half + 1;
    std::vector<double> hist(static_cast<size_t>(side * side), 0.0);
    for (const Face& f : faces) {
        const double c = f.normal.dot(guess);
        if (std::abs(c) < cos_cone) continue;
        const Eigen::Vector3d n = c < 0 ? Eigen::Vector3d(-f.normal) : f.normal;
        const int i = static_cast<int>(std::lround(n.dot(b1) / std::abs(c) / bin)) + half;
        const int j = static_cast<int>(std::lround(n.dot(b2) / std::abs(c) / bin)) + half;
        if (i >= 0 && i < side && j >= 0 && j < side)
            hist[static_cast<size_t>(i * side + j)] += f.area;
    }
    double best = -1;
    int bi = half, bj = half;
    for (int i = 0; i < side; ++i)
        for (int j = 0; j < side; ++j) {
            double s = 0;
            for (int di = -2; di <= 2; ++di)
                for (int dj = -2; dj <= 2; ++dj) {
                    const int a = i + di, b = j + dj;
                    if (a >= 0 && a < side && b >= 0 && b < side)
                        s += hist[static_cast<size_t>(a * side + b)];
                }
            if (s > best) best = s, bi = i, bj = j;
        }
    if (!(best > 0)) return guess;
    Eigen::Vector3d axis = (guess + (bi - half) * bin * b1 + (bj - half) * bin * b2).normalized();
    constexpr double kKernel = 5.0 * kDeg;
    const double cos_cut = std::cos(3 * kKernel), cos_settled = std::cos(1e-4 * kDeg);
    for (int it = 0; it < 100; ++it) {
        Eigen::Vector3d sum = Eigen::Vector3d::Zero();
        for (const Face& f : faces) {
            const double c = f.normal.dot(axis);
            if (std::abs(c) < cos_cut) continue;
            const double theta = std::acos(std::min(1.0, std::abs(c))) / kKernel;
            sum += (c < 0 ? -f.area : f.area) * std::exp(-0.5 * theta * theta) * f.normal;
        }
        if (!(sum.norm() > 0)) break;
        const Eigen::Vector3d next = sum.normalized();
        const bool settled = next.dot(axis) >= cos_settled;
        axis = next;
        if (settled) break;
    }
    return axis;
}

}  // namespace

void GravityFrameConfig::Validate() const {
    const auto angle = [](double v, const char* field) {
        if (!(v > 0 && v < 90))
            throw core::ConfigError(std::string("gravity_frame.") + field +
                                    ": must be in (0, 90) degrees");
    };
    angle(search_cone_deg, "search_cone_deg");
    angle(horizontal_tolerance_deg, "horizontal_tolerance_deg");
    angle(wall_tolerance_deg, "wall_tolerance_deg");
    const auto fraction = [](double v, const char* field) {
        if (!(v >= 0 && v <= 1))
            throw core::ConfigError(std::string("gravity_frame.") + field + ": must be in [0, 1]");
    };
    fraction(min_horizontal_fraction, "min_horizontal_fraction");
    fraction(min_wall_fraction, "min_wall_fraction");
    fraction(min_wall_agreement, "min_wall_agreement");
    fraction(floor_share, "floor_share");
    if (!(level_bin_m > 0)) throw core::ConfigError("gravity_frame.level_bin_m: must be > 0");
    if (!(floor_below_cameras_m >= 0))
        throw core::ConfigError("gravity_frame.floor_below_cameras_m: must be >= 0");
}

nlohmann::json GravityFrameConfig::ToJson() const {
    return {{"search_cone_deg", search_cone_deg},
            {"horizontal_tolerance_deg", horizontal_tolerance_deg},
            {"wall_tolerance_deg", wall_tolerance_deg},
            {"min_horizontal_fraction", min_horizontal_fraction},
            {"min_wall_fraction", min_wall_fraction},
            {"min_wall_agreement", min_wall_agreement},
            {"level_bin_m", level_bin_m},
            {"floor_share", floor_share},
            {"floor_below_cameras_m", floor_below_cameras_m}};
}

nlohmann::json GravityFrame::ToJson() const {
    return {
        {"up", up_from_surfaces ? "horizontal surfaces"
                                : "the cameras' mean up (too little horizontal surface)"},
        {"up_correction_deg", up_correction_deg},
        {"horizontal_area_m2", horizontal_area_m2},
        {"total_area_m2", total_area_m2},
        {"up_from_surfaces", up_from_surfaces},
        {"floor_found", floor_found},
        {"yaw_from_walls", yaw_from_walls},
        {"z0",
         floor_found
             ? "the lowest horizontal level below the cameras (the floor where the scan sees it)"
             : "the first camera (no horizontal level below the cameras)"},
        {"floor_area_m2", floor_area_m2},
        {"first_camera_height_m", first_camera_height_m},
        {"yaw", yaw_from_walls
                    ? "walls along X and Y"
                    : "X along the first camera's right (walls too few or not at right angles)"},
        {"wall_area_m2", wall_area_m2},
        {"wall_agreement", wall_agreement},
        {"xy0", "the first camera"}};
}

GravityFrame EstimateGravityFrame(const core::Scene& mesh,
                                  const std::vector<Eigen::Isometry3d>& camera_poses,
                                  const GravityFrameConfig& config) {
    config.Validate();
    GravityFrame out;
    const Eigen::Isometry3d first =
        camera_poses.empty() ? Eigen::Isometry3d::Identity() : camera_poses.front();
    // The cameras' mean up (OpenCV: -y).
    Eigen::Vector3d camera_up = Eigen::Vector3d::Zero();
    for (const auto& p : camera_poses) camera_up -= p.linear().col(1);
    camera_up =
        camera_up.norm() > 1e-9 ? camera_up.normalized() : Eigen::Vector3d(-first.linear().col(1));

    const std::vector<Face> faces = Faces(mesh);
    for (const Face& f : faces) out.total_area_m2 += f.area;
    const double cos_horizontal = std::cos(config.horizontal_tolerance_deg * kDeg);

    // Up: the dominant horizontal axis, oriented like the cameras' up.
    Eigen::Vector3d up = camera_up;
    if (!faces.empty()) {
        Eigen::Vector3d axis = DominantAxis(faces, camera_up, config.search_cone_deg * kDeg);
        if (axis.dot(camera_up) < 0) axis = -axis;
        double horizontal = 0;
        for (const Face& f : faces)
            if (std::abs(f.normal.dot(axis)) >= cos_horizontal) horizontal += f.area;
        if (horizontal > 0 && horizontal >= config.min_horizontal_fraction * out.total_area_m2) {
            up = axis;
            out.up_from_surfaces = true;
            out.horizontal_area_m2 = horizontal;
        }
    }
    out.up_correction_deg = std::acos(std::clamp(up.dot(camera_up), -1.0, 1.0)) / kDeg;

    // Floor: the lowest level below every camera holding floor_share of the largest level there.
    const double first_height = first.translation().dot(up);
    double lowest_camera = first_height;
    for (const auto& p : camera_poses)
        lowest_camera = std::min(lowest_camera, p.translation().dot(up));
    const double ceiling_of_floor = lowest_camera - config.floor_below_cameras_m;
    struct Low {
        double height, area;
    };
    std::vector<Low> low;  // horizontal faces below ceiling_of_floor
    double h_min = ceiling_of_floor;
    if (out.up_from_surfaces)
        for (const Face& f : faces) {
            const double h = f.centroid.dot(up);
            if (h < ceiling_of_floor && std::abs(f.normal.dot(up)) >= cos_horizontal) {
                low.push_back({h, f.area});
                h_min = std::min(h_min, h);
            }
        }
    double floor_height = first_height;
    if (!low.empty()) {
        const double bin = config.level_bin_m;
        const auto bins = static_cast<size_t>(std::floor((ceiling_of_floor - h_min) / bin)) + 1;
        std::vector<double> level(bins, 0.0);
        for (const Low& f : low)
            level[std::min(bins - 1, static_cast<size_t>((f.height - h_min) / bin))] += f.area;
        // A level is a bin with its two neighbours (a floor +-2 cm of noise spans three bins).
        std::vector<double> smooth(bins, 0.0);
        for (size_t b = 0; b < bins; ++b)
            for (size_t k = b == 0 ? 0 : b - 1; k <= std::min(bins - 1, b + 1); ++k)
                smooth[b] += level[k];
        const double largest = *std::max_element(smooth.begin(), smooth.end());
        size_t b = 0;
        while (smooth[b] < config.floor_share * largest) ++b;
        // The level's own bin is the fullest of the three; its height is the area-weighted mean of
        // the faces within a bin and a half of it.
        const size_t first_of_three = b == 0 ? 0 : b - 1;
        for (size_t k = first_of_three; k <= std::min(bins - 1, b + 1); ++k)
            if (level[k] > level[b]) b = k;
        const double centre = h_min + (static_cast<double>(b) + 0.5) * bin;
        double area = 0, moment = 0;
        for (const Low& f : low)
            if (std::abs(f.height - centre) <= 1.5 * bin)
                area += f.area, moment += f.area * f.height;
        if (area > 0) {
            out.floor_found = true;
            out.floor_area_m2 = area;
            floor_height = moment / area;
            out.first_camera_height_m = first_height - floor_height;
        }
    }

    // Yaw: walls along X and Y, the Manhattan direction nearest the first camera's right.
    Eigen::Vector3d x_ref = first.linear().col(0) - first.linear().col(0).dot(up) * up;
    x_ref = x_ref.norm() > 1e-6 ? x_ref.normalized() : Perpendicular(up);
    const Eigen::Vector3d y_ref = up.cross(x_ref);
    const double sin_wall = std::sin(config.wall_tolerance_deg * kDeg);
    double c4 = 0, s4 = 0;
    for (const Face& f : faces) {
        if (std::abs(f.normal.dot(up)) > sin_wall) continue;
        const double theta = std::atan2(f.normal.dot(y_ref), f.normal.dot(x_ref));
        c4 += f.area * std::cos(4 * theta);
        s4 += f.area * std::sin(4 * theta);
        out.wall_area_m2 += f.area;
    }
    Eigen::Vector3d x_axis = x_ref;
    if (out.wall_area_m2 > 0) {
        out.wall_agreement = std::hypot(c4, s4) / out.wall_area_m2;
        if (out.wall_area_m2 >= config.min_wall_fraction * out.total_area_m2 &&
            out.wall_agreement >= config.min_wall_agreement) {
            const double psi = std::atan2(s4, c4) / 4.0;  // (-45, 45] degrees from x_ref
            x_axis = std::cos(psi) * x_ref + std::sin(psi) * y_ref;
            out.yaw_from_walls = true;
        }
    }
    Eigen::Matrix3d world_from_input;
    world_from_input.row(0) = x_axis.transpose();
    world_from_input.row(1) = up.cross(x_axis).transpose();
    world_from_input.row(2) = up.transpose();
    const Eigen::Vector3d origin = first.translation() - (first_height - floor_height) * up;
    out.world_from_input.linear() = world_from_input;
    out.world_from_input.translation() = -(world_from_input * origin);
    return out;
}

}  // namespace utto::recon

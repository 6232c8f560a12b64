// The gravity frame of a reconstruction from its geometry (recon/gravity_frame.hpp), against
// hand-made rooms placed in a known, tilted "tracking" frame: the frame found must undo the
// placement up to a turn about Z by a multiple of 90 degrees, with the floor at z = 0 and the first
// camera at x = y = 0.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "utto/core/error.hpp"
#include "utto/recon/gravity_frame.hpp"
#include "utto/synth/trajectory.hpp"

using namespace utto;

namespace {

constexpr double kDeg = M_PI / 180.0;

struct MeshBuilder {
    std::vector<Eigen::Vector3d> vertices;
    std::vector<Eigen::Vector3i> faces;
    // The rectangle corner, corner + u, corner + u + v, corner + v as two triangles.
    void Quad(const Eigen::Vector3d& corner, const Eigen::Vector3d& u, const Eigen::Vector3d& v) {
        const int base = static_cast<int>(vertices.size());
        for (const Eigen::Vector3d& p :
             {corner, Eigen::Vector3d(corner + u), Eigen::Vector3d(corner + u + v),
              Eigen::Vector3d(corner + v)})
            vertices.push_back(p);
        faces.emplace_back(base, base + 1, base + 2);
        faces.emplace_back(base, base + 2, base + 3);
    }
    core::Scene Build(const Eigen::Isometry3d& placement) const {
        core::Scene s;
        s.positions.resize(static_cast<Eigen::Index>(vertices.size()), 3);
        for (size_t i = 0; i < vertices.size(); ++i)
            s.positions.row(static_cast<Eigen::Index>(i)) =
                (placement * vertices[i]).cast<float>().transpose();
        s.faces.resize(static_cast<Eigen::Index>(faces.size()), 3);
        for (size_t i = 0; i < faces.size(); ++i)
            s.faces.row(static_cast<Eigen::Index>(i)) = faces[i].transpose();
        return s;
    }
};

// A 4 x 5 m room, 2.6 m high, walls at 20 degrees of yaw, with a table, a bed and (optionally) a
// floor and a ceiling; a 1 cm^2 speck 20 cm under the floor (TSDF debris).
MeshBuilder Room(bool floor, bool ceiling, bool furniture) {
    MeshBuilder m;
    const Eigen::Matrix3d yaw =
        Eigen::AngleAxisd(20 * kDeg, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const Eigen::Vector3d ex = yaw.col(0), ey = yaw.col(1), ez = Eigen::Vector3d::UnitZ();
    if (floor) m.Quad(Eigen::Vector3d::Zero(), 4 * ex, 5 * ey);
    if (ceiling) m.Quad(2.6 * ez, 4 * ex, 5 * ey);
    m.Quad(Eigen::Vector3d::Zero(), 4 * ex, 2.6 * ez);
    m.Quad(5 * ey, 4 * ex, 2.6 * ez);
    m.Quad(Eigen::Vector3d::Zero(), 5 * ey, 2.6 * ez);
    m.Quad(4 * ex, 5 * ey, 2.6 * ez);
    if (furniture) {
        m.Quad(1.0 * ex + 1.0 * ey + 0.75 * ez, 1.2 * ex, 0.8 * ey);  // table top
        m.Quad(2.0 * ex + 3.0 * ey + 0.5 * ez, 1.6 * ex, 1.9 * ey);   // bed
    }
    if (floor) m.Quad(2.0 * ex + 2.0 * ey - 0.2 * ez, 0.1 * ex, 0.1 * ey);
    return m;
}

// Camera-to-world (OpenCV axes) at `eye` looking along yaw with pitch and roll.
Eigen::Isometry3d Camera(const Eigen::Vector3d& eye, double yaw, double pitch, double roll) {
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() = synth::LookRotation(yaw, pitch, roll);
    pose.translation() = eye;
    return pose;
}

// A walk at 1.4 m with pitches of `pitch` +- `sweep` degrees and rolls of +-3.
std::vector<Eigen::Isometry3d> Walk(double pitch = -10, double sweep = 12) {
    std::vector<Eigen::Isometry3d> poses;
    for (int i = 0; i < 40; ++i) {
        const Eigen::Vector3d eye(1.0 + 0.05 * i, 1.2 + 0.04 * i, 1.4 + 0.05 * std::sin(0.3 * i));
        poses.push_back(Camera(eye, 0.6 + 0.05 * i, (pitch + sweep * std::sin(0.2 * i)) * kDeg,
                               3 * std::sin(0.5 * i) * kDeg));
    }
    return poses;
}

// The room's floor as a 10 cm grid whose vertices are jittered by 1 cm in height: face normals
// spread by several degrees about the up, as a TSDF floor's do.
void NoisyFloor(MeshBuilder& m, uint32_t seed) {
    const Eigen::Matrix3d yaw =
        Eigen::AngleAxisd(20 * kDeg, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    std::mt19937 rng(seed);
    std::normal_distribution<double> jitter(0.0, 0.01);
    const int nx = 40, ny = 50, base = static_cast<int>(m.vertices.size());
    for (int i = 0; i <= nx; ++i)
        for (int j = 0; j <= ny; ++j)
            m.vertices.push_back(yaw * Eigen::Vector3d(0.1 * i, 0.1 * j, jitter(rng)));
    const auto at = [&](int i, int j) { return base + i * (ny + 1) + j; };
    for (int i = 0; i < nx; ++i)
        for (int j = 0; j < ny; ++j) {
            m.faces.emplace_back(at(i, j), at(i + 1, j), at(i + 1, j + 1));
            m.faces.emplace_back(at(i, j), at(i + 1, j + 1), at(i, j + 1));
        }
}

// The tracking frame: the first camera's (as `utto reconstruct` starts), so the room is tilted.
Eigen::Isometry3d TrackingFromWorld(const std::vector<Eigen::Isometry3d>& world_poses) {
    return world_poses.front().inverse();
}

std::vector<Eigen::Isometry3d> Moved(const Eigen::Isometry3d& t,
                                     const std::vector<Eigen::Isometry3d>& poses) {
    std::vector<Eigen::Isometry3d> out;
    for (const auto& p : poses) out.push_back(t * p);
    return out;
}

// gravity_from_world must be a turn about Z; returns that turn's angle.
double TurnAboutZ(const Eigen::Isometry3d& gravity_from_world) {
    const Eigen::Matrix3d r = gravity_from_world.linear();
    EXPECT_LT(std::acos(std::min(1.0, r(2, 2))), 1e-4) << "up is off\n" << r;
    return std::atan2(r(1, 0), r(0, 0));
}

double DistanceToRightAngles(double angle) {
    const double q = angle / (M_PI / 2);
    return std::abs(q - std::round(q)) * 90.0;  // degrees
}

}  // namespace

TEST(GravityFrame, FloorTablesAndWallsGiveUpFloorAndYaw) {
    const auto world_poses = Walk();
    const Eigen::Isometry3d tracking_from_world = TrackingFromWorld(world_poses);
    const core::Scene mesh = Room(true, true, true).Build(tracking_from_world);
    const auto g = recon::EstimateGravityFrame(mesh, Moved(tracking_from_world, world_poses));
    EXPECT_TRUE(g.up_from_surfaces);
    EXPECT_TRUE(g.floor_found);
    EXPECT_TRUE(g.yaw_from_walls);
    EXPECT_NEAR(g.wall_agreement, 1.0, 1e-9);
    EXPECT_NEAR(g.floor_area_m2, 20.0, 1e-3);  // the speck is not the floor
    EXPECT_NEAR(g.horizontal_area_m2, 20 + 20 + 0.96 + 3.04 + 0.01,
                1e-3);  // floor, ceiling, table, bed, speck
    EXPECT_NEAR(g.first_camera_height_m, world_poses.front().translation().z(), 1e-5);
    EXPECT_GT(g.up_correction_deg, 0.5);  // the cameras' mean up is not the answer
    const Eigen::Isometry3d gravity_from_world = g.world_from_input * tracking_from_world;
    const double turn = TurnAboutZ(gravity_from_world);
    EXPECT_LT(DistanceToRightAngles(turn + 20 * kDeg),
              1e-3);  // the walls, at 20 degrees, along X and Y
    // Of the four, X is the wall direction nearest the first camera's right.
    const Eigen::Vector3d right =
        (gravity_from_world.linear() * world_poses.front().linear().col(0));
    EXPECT_GT(right.x(), std::cos(45 * kDeg)) << right.transpose();
    // The floor at z = 0, the first camera at x = y = 0.
    EXPECT_NEAR((gravity_from_world * Eigen::Vector3d(1, 1, 0)).z(), 0.0, 1e-5);
    EXPECT_LT((gravity_from_world * world_poses.front().translation()).head<2>().norm(), 1e-5);
}

// Cameras pitched 37 degrees down (as over a desk) put the true up near the search cone's edge,
// and a noisy floor spreads its normals across that edge: the mean shift still finds the up.
TEST(GravityFrame, SteeplyPitchedCamerasAndANoisyFloor) {
    const auto world_poses = Walk(-37, 2);
    const Eigen::Isometry3d tracking_from_world = TrackingFromWorld(world_poses);
    MeshBuilder m = Room(false, false, false);
    NoisyFloor(m, 5);
    const auto g = recon::EstimateGravityFrame(m.Build(tracking_from_world),
                                               Moved(tracking_from_world, world_poses));
    EXPECT_TRUE(g.up_from_surfaces);
    EXPECT_TRUE(g.floor_found);
    EXPECT_GT(g.up_correction_deg, 30.0);
    const Eigen::Matrix3d r = (g.world_from_input * tracking_from_world).linear();
    EXPECT_LT(std::acos(std::min(1.0, r(2, 2))) / kDeg, 0.5) << r;  // without the mean shift: 1.1
    EXPECT_NEAR((g.world_from_input * tracking_from_world * Eigen::Vector3d(1, 1, 0)).z(), 0.0,
                0.01);
}

TEST(GravityFrame, NoFloorBelowTheCamerasKeepsTheFirstCameraAtZeroHeight) {
    const auto world_poses = Walk();
    const Eigen::Isometry3d tracking_from_world = TrackingFromWorld(world_poses);
    const core::Scene mesh =
        Room(false, true, false).Build(tracking_from_world);  // walls and ceiling
    const auto g = recon::EstimateGravityFrame(mesh, Moved(tracking_from_world, world_poses));
    EXPECT_TRUE(g.up_from_surfaces);  // the ceiling is horizontal too
    EXPECT_FALSE(g.floor_found);
    const Eigen::Isometry3d gravity_from_world = g.world_from_input * tracking_from_world;
    TurnAboutZ(gravity_from_world);
    EXPECT_LT((gravity_from_world * world_poses.front().translation()).norm(), 1e-5);
}

TEST(GravityFrame, WithoutHorizontalSurfacesTheCamerasMeanUpIsKept) {
    const auto world_poses = Walk();
    const Eigen::Isometry3d tracking_from_world = TrackingFromWorld(world_poses);
    const core::Scene mesh = Room(false, false, false).Build(tracking_from_world);  // walls only
    const auto tracking_poses = Moved(tracking_from_world, world_poses);
    const auto g = recon::EstimateGravityFrame(mesh, tracking_poses);
    EXPECT_FALSE(g.up_from_surfaces);
    EXPECT_FALSE(g.floor_found);
    EXPECT_NEAR(g.up_correction_deg, 0.0, 1e-5);
    Eigen::Vector3d camera_up = Eigen::Vector3d::Zero();
    for (const auto& p : tracking_poses) camera_up -= p.linear().col(1);
    EXPECT_LT(
        (g.world_from_input.linear() * camera_up.normalized() - Eigen::Vector3d::UnitZ()).norm(),
        1e-9);
}

TEST(GravityFrame, ConfigIsValidated) {
    recon::GravityFrameConfig c;
    c.search_cone_deg = 95;
    EXPECT_THROW(c.Validate(), core::ConfigError);
    c = {};
    c.floor_share = 1.5;
    EXPECT_THROW(c.Validate(), core::ConfigError);
    c = {};
    c.level_bin_m = 0;
    EXPECT_THROW(c.Validate(), core::ConfigError);
}

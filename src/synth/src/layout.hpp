#pragma once
// Private to the room generator: oriented footprints, the wall list and the free-space checks.

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "utto/synth/random.hpp"

namespace utto::synth::detail {

/// An oriented box: footprint centre, half extents along local x and y, yaw, z interval.
struct Obb {
    Eigen::Vector2d c{0, 0};
    Eigen::Vector2d half{0, 0};
    double yaw = 0.0;
    double z0 = 0.0, z1 = 0.0;
};

/// True when the footprints, each grown by `margin`, overlap and the z intervals overlap.
bool Overlap(const Obb& a, const Obb& b, double margin);

struct Opening {
    double s0 = 0, s1 = 0, z0 = 0, z1 = 0;
    bool door = false;
};

struct Wall {
    Eigen::Vector2d a{0, 0}, b{0, 0};
    Eigen::Vector2d u{1, 0};  ///< unit direction a -> b
    Eigen::Vector2d n{0, 1};  ///< unit inward normal
    double length = 0.0;
    std::vector<Opening> openings;
};

/// A placement against a wall or in free space: footprint centre and yaw (local +y = front).
struct Pose2 {
    Eigen::Vector2d c{0, 0};
    double yaw = 0.0;
    int wall = -1;
};

class Layout {
  public:
    explicit Layout(std::vector<Eigen::Vector2d> outline);
    [[nodiscard]] const std::vector<Eigen::Vector2d>& outline() const { return outline_; }
    [[nodiscard]] std::vector<Wall>& walls() { return walls_; }
    [[nodiscard]] const std::vector<Wall>& walls() const { return walls_; }
    /// Inside the outline (with `inset`) and free of every occupied box grown by `clearance`.
    [[nodiscard]] bool Fits(const Obb& box, double clearance, double inset = 0.002) const;
    void Occupy(const Obb& box) { occupied_.push_back(box); }
    /// Box of size (w, d) at height [z0, z0 + h] with its back `gap` from wall `wall` at s.
    [[nodiscard]] Obb AgainstWall(int wall, double s, double w, double d, double z0, double h,
                                  double gap) const;
    /// Random placement of a (w, d, h) box against a wall; empty when nothing fits in `tries`.
    std::optional<Pose2> PlaceAgainstWall(core::Rng& rng, double w, double d, double z0, double h,
                                          double gap, double clearance, int tries = 60,
                                          int only_wall = -1);
    /// Random placement in free space with yaw from `yaws`; empty when nothing fits.
    std::optional<Pose2> PlaceFree(core::Rng& rng, double w, double d, double h, double clearance,
                                   const std::vector<double>& yaws, int tries = 80);

  private:
    std::vector<Eigen::Vector2d> outline_;
    std::vector<Wall> walls_;
    std::vector<Obb> occupied_;
};

/// (x, y) rotated by `yaw` about the origin: a point of an object's local frame, relative to its
/// centre, in the world.
Eigen::Vector2d Rot(double yaw, double x, double y);

/// Yaw whose local +y axis points along `front`.
double YawFacing(const Eigen::Vector2d& front);

}  // namespace utto::synth::detail

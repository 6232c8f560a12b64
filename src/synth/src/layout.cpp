#include "layout.hpp"

#include <array>
#include <cmath>

#include "room_context.hpp"
#include "utto/synth/room.hpp"

namespace utto::synth {

bool InsidePolygon(const std::vector<Eigen::Vector2d>& polygon, double x, double y) {
    bool inside = false;
    const size_t n = polygon.size();
    for (size_t i = 0, j = n - 1; i < n; j = i++) {
        const Eigen::Vector2d& a = polygon[i];
        const Eigen::Vector2d& b = polygon[j];
        if ((a.y() > y) != (b.y() > y) &&
            x < (b.x() - a.x()) * (y - a.y()) / (b.y() - a.y()) + a.x()) {
            inside = !inside;
        }
    }
    return inside;
}

namespace detail {
namespace {

std::array<Eigen::Vector2d, 2> Axes(double yaw) {
    const double c = std::cos(yaw), s = std::sin(yaw);
    return {Eigen::Vector2d(c, s), Eigen::Vector2d(-s, c)};
}

std::array<Eigen::Vector2d, 4> Corners(const Obb& b, double grow) {
    const auto ax = Axes(b.yaw);
    const Eigen::Vector2d ex = ax[0] * (b.half.x() + grow), ey = ax[1] * (b.half.y() + grow);
    return {b.c - ex - ey, b.c + ex - ey, b.c + ex + ey, b.c - ex + ey};
}

}  // namespace

bool Overlap(const Obb& a, const Obb& b, double margin) {
    if (a.z1 <= b.z0 || b.z1 <= a.z0) return false;
    const auto aa = Axes(a.yaw), ba = Axes(b.yaw);
    const std::array<Eigen::Vector2d, 4> axes = {aa[0], aa[1], ba[0], ba[1]};
    const Eigen::Vector2d d = b.c - a.c;
    for (const Eigen::Vector2d& ax : axes) {
        const double ra = (a.half.x() + margin) * std::abs(aa[0].dot(ax)) +
                          (a.half.y() + margin) * std::abs(aa[1].dot(ax));
        const double rb =
            b.half.x() * std::abs(ba[0].dot(ax)) + b.half.y() * std::abs(ba[1].dot(ax));
        if (std::abs(d.dot(ax)) >= ra + rb) return false;
    }
    return true;
}

Obb ObjectBox(const RoomObject& o) {
    Obb b;
    b.c = o.center.head<2>();
    b.half = 0.5 * o.size.head<2>();
    b.yaw = o.yaw;
    b.z0 = o.center.z() - 0.5 * o.size.z();
    b.z1 = o.center.z() + 0.5 * o.size.z();
    return b;
}

Eigen::Vector2d Rot(double yaw, double x, double y) {
    return {std::cos(yaw) * x - std::sin(yaw) * y, std::sin(yaw) * x + std::cos(yaw) * y};
}

double YawFacing(const Eigen::Vector2d& front) { return std::atan2(-front.x(), front.y()); }

Layout::Layout(std::vector<Eigen::Vector2d> outline) : outline_(std::move(outline)) {
    for (size_t i = 0; i < outline_.size(); ++i) {
        Wall w;
        w.a = outline_[i];
        w.b = outline_[(i + 1) % outline_.size()];
        w.length = (w.b - w.a).norm();
        w.u = (w.b - w.a) / w.length;
        w.n = Eigen::Vector2d(-w.u.y(), w.u.x());
        walls_.push_back(w);
    }
}

bool Layout::Fits(const Obb& box, double clearance, double inset) const {
    for (const Eigen::Vector2d& p : Corners(box, inset)) {
        if (!InsidePolygon(outline_, p.x(), p.y())) return false;
    }
    const auto ax = Axes(box.yaw);
    for (const Eigen::Vector2d& v : outline_) {
        const Eigen::Vector2d d = v - box.c;
        if (std::abs(d.dot(ax[0])) < box.half.x() + inset &&
            std::abs(d.dot(ax[1])) < box.half.y() + inset)
            return false;
    }
    for (const Obb& o : occupied_) {
        if (Overlap(box, o, clearance)) return false;
    }
    return true;
}

Obb Layout::AgainstWall(int wall, double s, double w, double d, double z0, double h,
                        double gap) const {
    const Wall& wl = walls_[static_cast<size_t>(wall)];
    Obb box;
    box.c = wl.a + wl.u * s + wl.n * (gap + 0.5 * d);
    box.half = Eigen::Vector2d(0.5 * w, 0.5 * d);
    box.yaw = YawFacing(wl.n);
    box.z0 = z0;
    box.z1 = z0 + h;
    return box;
}

std::optional<Pose2> Layout::PlaceAgainstWall(core::Rng& rng, double w, double d, double z0,
                                              double h, double gap, double clearance, int tries,
                                              int only_wall) {
    const int nw = static_cast<int>(walls_.size());
    for (int t = 0; t < tries; ++t) {
        const int wi = only_wall >= 0 ? only_wall : rng.Int(0, nw - 1);
        const Wall& wl = walls_[static_cast<size_t>(wi)];
        if (wl.length < w + 0.02) continue;
        // Half the tries push the object into a corner, the rest spread it along the wall.
        const double lo = 0.5 * w + 0.01, hi = wl.length - 0.5 * w - 0.01;
        double s = rng.Uniform(lo, hi);
        if (rng.Chance(0.35)) s = rng.Chance(0.5) ? lo : hi;
        const Obb box = AgainstWall(wi, s, w, d, z0, h, gap);
        if (!Fits(box, clearance)) continue;
        Occupy(box);
        return Pose2{box.c, box.yaw, wi};
    }
    return std::nullopt;
}

std::optional<Pose2> Layout::PlaceFree(core::Rng& rng, double w, double d, double h,
                                       double clearance, const std::vector<double>& yaws,
                                       int tries) {
    Eigen::Vector2d lo = outline_[0], hi = outline_[0];
    for (const auto& p : outline_) {
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
    }
    for (int t = 0; t < tries; ++t) {
        Obb box;
        const double y = rng.Uniform(lo.y(), hi.y());  // y before x: see RoomContext::rng
        const double x = rng.Uniform(lo.x(), hi.x());
        box.c = Eigen::Vector2d(x, y);
        box.half = Eigen::Vector2d(0.5 * w, 0.5 * d);
        box.yaw = yaws[static_cast<size_t>(rng.Int(0, static_cast<int>(yaws.size()) - 1))];
        box.z0 = 0.0;
        box.z1 = h;
        if (!Fits(box, clearance, clearance)) continue;
        Occupy(box);
        return Pose2{box.c, box.yaw, -1};
    }
    return std::nullopt;
}

}  // namespace detail
}  // namespace utto::synth

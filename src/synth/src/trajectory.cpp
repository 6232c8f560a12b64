#include "utto/synth/trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <memory>
#include <numbers>
#include <string>
#include <utility>

#include "utto/core/error.hpp"
#include "utto/render/depth_renderer.hpp"
#include "utto/synth/random.hpp"
#include "view_planner.hpp"

namespace utto::synth {
namespace {

constexpr double kCell = 0.05;
constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kGoodScore =
    0.01;  ///< observability beyond which a view counts as fully constrained
constexpr double kGoodMotion = 0.02;  ///< likewise for a translation along the direction of travel
constexpr double kRoundFraction = 0.9;  ///< share of the walk round the frames cover
constexpr double kRampSeconds = 2.0;    ///< the scan starts from rest and reaches walking speed
constexpr double kCoverCell = 0.1;      ///< cell size (m) of the view planner's coverage count

int64_t CellKey(const Eigen::Vector3d& p, double cell) {
    const auto c = [cell](double x) {
        return static_cast<int64_t>(std::floor(x / cell)) + (int64_t{1} << 20);
    };
    return (c(p.x()) << 42) | (c(p.y()) << 21) | c(p.z());
}

struct Grid {
    Eigen::Vector2d origin{0, 0};
    int nx = 0, ny = 0;
    std::vector<uint8_t> free;
    [[nodiscard]] Eigen::Vector2d Centre(int i, int j) const {
        return origin + kCell * Eigen::Vector2d(i + 0.5, j + 0.5);
    }
    [[nodiscard]] bool Free(const Eigen::Vector2d& p) const {
        const int i = static_cast<int>(std::floor((p.x() - origin.x()) / kCell));
        const int j = static_cast<int>(std::floor((p.y() - origin.y()) / kCell));
        return i >= 0 && j >= 0 && i < nx && j < ny && free[static_cast<size_t>(j * nx + i)] != 0;
    }
};

double SegmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                       const Eigen::Vector2d& b) {
    const Eigen::Vector2d ab = b - a;
    const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    return (a + t * ab - p).norm();
}

Grid FreeSpace(const Room& room, const TrajectoryOptions& o) {
    Grid g;
    Eigen::Vector2d lo = room.outline[0], hi = room.outline[0];
    for (const auto& p : room.outline) {
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
    }
    g.origin = lo;
    g.nx = static_cast<int>(std::ceil((hi.x() - lo.x()) / kCell));
    g.ny = static_cast<int>(std::ceil((hi.y() - lo.y()) / kCell));
    g.free.assign(static_cast<size_t>(g.nx * g.ny), 0);
    for (int j = 0; j < g.ny; ++j) {
        for (int i = 0; i < g.nx; ++i) {
            const Eigen::Vector2d c = g.Centre(i, j);
            if (!InsidePolygon(room.outline, c.x(), c.y())) continue;
            bool ok = true;
            for (size_t k = 0; k < room.outline.size() && ok; ++k) {
                ok = SegmentDistance(c, room.outline[k],
                                     room.outline[(k + 1) % room.outline.size()]) >=
                     o.wall_clearance_m;
            }
            for (const RoomObject& obj : room.objects) {
                if (!ok) break;
                if (obj.structural || obj.center.z() - 0.5 * obj.size.z() > o.max_height_m + 0.3)
                    continue;
                const Eigen::Vector2d d = c - obj.center.head<2>();
                const double lx = std::abs(std::cos(obj.yaw) * d.x() + std::sin(obj.yaw) * d.y()) -
                                  0.5 * obj.size.x();
                const double ly = std::abs(-std::sin(obj.yaw) * d.x() + std::cos(obj.yaw) * d.y()) -
                                  0.5 * obj.size.y();
                ok = Eigen::Vector2d(std::max(lx, 0.0), std::max(ly, 0.0)).norm() >=
                     o.object_clearance_m;
            }
            g.free[static_cast<size_t>(j * g.nx + i)] = ok ? 1 : 0;
        }
    }
    return g;
}

// Breadth-first path between cells (8-connected); empty when unreachable.
std::vector<int> CellPath(const Grid& g, int from, int to) {
    std::vector<int> prev(g.free.size(), -1);
    std::deque<int> queue{from};
    prev[static_cast<size_t>(from)] = from;
    while (!queue.empty() && prev[static_cast<size_t>(to)] < 0) {
        const int c = queue.front();
        queue.pop_front();
        const int ci = c % g.nx, cj = c / g.nx;
        for (int dj = -1; dj <= 1; ++dj) {
            for (int di = -1; di <= 1; ++di) {
                const int i = ci + di, j = cj + dj;
                if ((di == 0 && dj == 0) || i < 0 || j < 0 || i >= g.nx || j >= g.ny) continue;
                const int n = j * g.nx + i;
                if (!g.free[static_cast<size_t>(n)] || prev[static_cast<size_t>(n)] >= 0) continue;
                if (di != 0 && dj != 0 &&
                    (!g.free[static_cast<size_t>(cj * g.nx + i)] ||
                     !g.free[static_cast<size_t>(j * g.nx + ci)]))
                    continue;
                prev[static_cast<size_t>(n)] = c;
                queue.push_back(n);
            }
        }
    }
    if (prev[static_cast<size_t>(to)] < 0) return {};
    std::vector<int> path{to};
    while (path.back() != from) path.push_back(prev[static_cast<size_t>(path.back())]);
    std::reverse(path.begin(), path.end());
    return path;
}

bool SegmentFree(const Grid& g, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / (0.5 * kCell))));
    for (int k = 0; k <= n; ++k) {
        if (!g.Free(a + (b - a) * (static_cast<double>(k) / n))) return false;
    }
    return true;
}

// The closed walk: the outline inset towards the interior, snapped to free cells and joined by
// grid paths, then shortcut where the straight line is free and smoothed (Chaikin).
std::vector<Eigen::Vector2d> Walk(const Room& room, const Grid& g, core::Rng& rng) {
    const auto& poly = room.outline;
    const size_t n = poly.size();
    Eigen::Vector2d lo = poly[0], hi = poly[0];
    for (const auto& p : poly) {
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
    }
    const double inset = std::clamp(0.3 * std::min(hi.x() - lo.x(), hi.y() - lo.y()), 0.8, 1.6) *
                         rng.Uniform(0.85, 1.1);
    std::vector<Eigen::Vector2d> ring;
    for (size_t k = 0; k < n; ++k) {
        const Eigen::Vector2d& a = poly[k];
        const Eigen::Vector2d& p = poly[(k + n - 1) % n];
        const Eigen::Vector2d& b = poly[(k + 1) % n];
        const Eigen::Vector2d u0 = (a - p).normalized(), u1 = (b - a).normalized();
        ring.push_back(
            a + inset * (Eigen::Vector2d(-u0.y(), u0.x()) + Eigen::Vector2d(-u1.y(), u1.x())));
    }
    std::vector<int> targets;
    for (size_t k = 0; k < ring.size(); ++k) {
        const Eigen::Vector2d a = ring[k], b = ring[(k + 1) % ring.size()];
        const int steps = std::max(1, static_cast<int>((b - a).norm() / 0.5));
        for (int s = 0; s < steps; ++s) {
            const Eigen::Vector2d t = a + (b - a) * (static_cast<double>(s) / steps);
            int best = -1;
            double best_d = std::numeric_limits<double>::max();
            for (int c = 0; c < static_cast<int>(g.free.size()); ++c) {
                if (!g.free[static_cast<size_t>(c)]) continue;
                const double d = (g.Centre(c % g.nx, c / g.nx) - t).squaredNorm();
                if (d < best_d) {
                    best_d = d;
                    best = c;
                }
            }
            if (best >= 0 && (targets.empty() || targets.back() != best)) targets.push_back(best);
        }
    }
    if (targets.empty())
        throw core::Error("synth: seed " + std::to_string(room.seed) +
                          ": no free floor space for the camera path");
    // Keep the targets reachable from the first one (the largest free region holds most of them).
    std::vector<Eigen::Vector2d> path;
    const int start = targets.front();
    int current = start;
    targets.push_back(start);
    for (size_t k = 1; k < targets.size(); ++k) {
        const std::vector<int> cells = CellPath(g, current, targets[k]);
        if (cells.empty()) continue;
        for (size_t c = (path.empty() ? 0 : 1); c < cells.size(); ++c)
            path.push_back(g.Centre(cells[c] % g.nx, cells[c] / g.nx));
        current = targets[k];
    }
    if (path.size() < 4)
        throw core::Error("synth: seed " + std::to_string(room.seed) +
                          ": the free floor space is too small for a camera path");
    std::vector<Eigen::Vector2d> simple{path.front()};
    for (size_t k = 1; k < path.size(); ++k) {
        if (k + 1 < path.size() && SegmentFree(g, simple.back(), path[k + 1]) &&
            (path[k + 1] - simple.back()).norm() < 1.5)
            continue;
        simple.push_back(path[k]);
    }
    for (int it = 0; it < 4; ++it) {
        std::vector<Eigen::Vector2d> s{simple.front()};
        for (size_t k = 0; k + 1 < simple.size(); ++k) {
            const Eigen::Vector2d q = 0.75 * simple[k] + 0.25 * simple[k + 1],
                                  r = 0.25 * simple[k] + 0.75 * simple[k + 1];
            s.push_back(g.Free(q) ? q : simple[k]);
            s.push_back(g.Free(r) ? r : simple[k + 1]);
        }
        s.push_back(simple.back());
        bool ok = true;
        for (size_t k = 0; k + 1 < s.size() && ok; ++k) ok = SegmentFree(g, s[k], s[k + 1]);
        if (!ok) break;
        simple = std::move(s);
    }
    return simple;
}

constexpr double kTwoPi = 2.0 * std::numbers::pi;

// Crowded rooms: the clearances are relaxed step by step; a room without any free walk gets a
// small loop around its freest reachable spot (the scan turns on the spot).
std::vector<Eigen::Vector2d> ChooseWalk(const Room& room, const TrajectoryOptions& o,
                                        const core::Rng& rng) {
    std::vector<Eigen::Vector2d> walk;
    Eigen::Vector2d fallback = Eigen::Vector2d::Zero();
    for (const auto& p : room.outline) fallback += p / static_cast<double>(room.outline.size());
    for (double relax : {1.0, 0.75, 0.55}) {
        TrajectoryOptions r = o;
        r.wall_clearance_m = std::max(0.35, o.wall_clearance_m * relax);
        r.object_clearance_m = std::max(0.2, o.object_clearance_m * relax);
        const Grid grid = FreeSpace(room, r);
        double best = std::numeric_limits<double>::max();
        for (int c = 0; c < static_cast<int>(grid.free.size()); ++c) {
            const Eigen::Vector2d x = grid.Centre(c % grid.nx, c / grid.nx);
            if (grid.free[static_cast<size_t>(c)] && (x - fallback).squaredNorm() < best) {
                best = (x - fallback).squaredNorm();
                fallback = x;
            }
        }
        try {
            core::Rng walk_rng = rng;
            walk = Walk(room, grid, walk_rng);
        } catch (const core::Error&) {
            walk.clear();
        }
        double length = 0.0;
        for (size_t k = 1; k < walk.size(); ++k) length += (walk[k] - walk[k - 1]).norm();
        if (length >= 2.0) break;
        walk.clear();
    }
    if (walk.empty()) {
        for (int k = 0; k <= 24; ++k) {
            const double a = 2.0 * std::numbers::pi * k / 24.0;
            walk.push_back(fallback + 0.15 * Eigen::Vector2d(std::cos(a), std::sin(a)));
        }
    }
    return walk;
}

// The closed walk parametrised by arc length s (taken modulo the length).
class ArcPath {
  public:
    explicit ArcPath(std::vector<Eigen::Vector2d> walk) : walk_(std::move(walk)) {
        for (size_t k = 1; k < walk_.size(); ++k)
            arc_.push_back(arc_.back() + (walk_[k] - walk_[k - 1]).norm());
    }
    [[nodiscard]] double Length() const { return arc_.back(); }
    [[nodiscard]] Eigen::Vector2d At(double s) const {
        const double L = arc_.back();
        s = std::fmod(s, L);
        if (s < 0) s += L;
        const size_t k =
            static_cast<size_t>(std::upper_bound(arc_.begin(), arc_.end(), s) - arc_.begin());
        const size_t i = std::clamp<size_t>(k, 1, walk_.size() - 1);
        const double t = (s - arc_[i - 1]) / std::max(1e-9, arc_[i] - arc_[i - 1]);
        return Eigen::Vector2d(walk_[i - 1] + t * (walk_[i] - walk_[i - 1]));
    }
    // The polyline has kinks; a hand does not: positions are averaged along the arc (Gaussian,
    // sigma 0.15 m) so the velocity turns over a few frames instead of one.
    [[nodiscard]] Eigen::Vector2d SmoothAt(double s) const {
        Eigen::Vector2d sum = Eigen::Vector2d::Zero();
        double wsum = 0.0;
        for (int k = -6; k <= 6; ++k) {
            const double w = std::exp(-0.5 * (k / 2.0) * (k / 2.0));
            sum += w * At(s + 0.075 * k);
            wsum += w;
        }
        return Eigen::Vector2d(sum / wsum);
    }
    [[nodiscard]] Eigen::Vector2d Tangent(double s) const {
        const Eigen::Vector2d d = At(s + 0.5) - At(s - 0.5);
        return d.norm() > 1e-9 ? Eigen::Vector2d(d.normalized()) : Eigen::Vector2d(1, 0);
    }

  private:
    std::vector<Eigen::Vector2d> walk_;
    std::vector<double> arc_{0.0};
};

// The operator starts from rest: every motion runs on a clock that accelerates from 0 to real
// time over the first kRampSeconds (C1), so frame 1 moves by millimetres, not a full step.
double Warp(double t) {
    return t <= 0.0           ? 0.0
           : t < kRampSeconds ? t * t / (2.0 * kRampSeconds)
                              : t - 0.5 * kRampSeconds;
}

// Slow look-around: sinusoids with periods and phases drawn per seed, on the warped clock. In big
// rooms the frames lie further apart; the operator turns more slowly there (`slow`), so the
// rotation between two returned frames stays that of a 15 Hz stream.
struct LookAround {
    const TrajectoryOptions* o = nullptr;
    double yaw_period = 0, pitch_period = 0, height_period = 0, roll_period = 0;
    double p1 = 0, p2 = 0, p3 = 0, p4 = 0;

    LookAround(const TrajectoryOptions& options, double slow, core::Rng& rng) : o(&options) {
        yaw_period = slow * rng.Uniform(10.0, 14.0);
        pitch_period = slow * rng.Uniform(6.0, 9.0);
        height_period = rng.Uniform(10.0, 16.0);
        roll_period = slow * rng.Uniform(4.0, 7.0);
        p1 = rng.Uniform(0, 2 * std::numbers::pi);
        p2 = rng.Uniform(0, 2 * std::numbers::pi);
        p3 = rng.Uniform(0, 2 * std::numbers::pi);
        p4 = rng.Uniform(0, 2 * std::numbers::pi);
    }
    [[nodiscard]] double Pitch(double t) const {
        return (o->pitch_deg +
                o->pitch_sweep_deg * std::sin(kTwoPi * Warp(t) / pitch_period + p2)) *
               kDeg;
    }
    [[nodiscard]] double Height(double t) const {
        const double mid_h = 0.5 * (o->min_height_m + o->max_height_m),
                     amp_h = 0.5 * (o->max_height_m - o->min_height_m);
        return mid_h + amp_h * std::sin(kTwoPi * Warp(t) / height_period + p3);
    }
    [[nodiscard]] double Sweep(double t) const {
        return o->yaw_sweep_deg * kDeg * std::sin(kTwoPi * Warp(t) / yaw_period + p1);
    }
    [[nodiscard]] double Roll(double t) const {
        return o->roll_deg * kDeg * std::sin(kTwoPi * Warp(t) / roll_period + p4);
    }
};

Eigen::Isometry3d CameraPose(const Eigen::Vector2d& p, double h, double yaw, double pitch,
                             double roll) {
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() = LookRotation(yaw, pitch, roll);
    pose.translation() = Eigen::Vector3d(p.x(), p.y(), h);
    return pose;
}

// Where along the arc the walk is at time t: from s0 at `speed` on the warped clock, with a slow
// surge.
struct WalkClock {
    double s0 = 0, speed = 0;
    [[nodiscard]] double Arc(double t) const {
        t = Warp(t);
        return s0 + speed * t + 0.05 * std::sin(kTwoPi * t / 9.0);
    }
};

// The view planner's candidates: 24 yaw offsets round the full circle (15 deg apart, index 0 =
// view_offset_deg, into the room; with world yaw, from the first frame's heading, so index j is
// the same compass direction at every knot) x 5 pitch offsets (12 deg apart, -24..+24). Looking
// into the room is not always best: from a walk past a bare stretch of floor the interior may show
// nothing but floor and a far wall, while the wall and furniture the operator passes pin every
// direction. Without planning, one candidate: view_offset_deg.
struct ViewCandidates {
    bool plan = false;
    int n_yaw = 1, n_pitch = 1;
    double view_offset_deg = 0;

    ViewCandidates(bool planned, double offset_deg)
        : plan(planned),
          n_yaw(planned ? 24 : 1),
          n_pitch(planned ? 5 : 1),
          view_offset_deg(offset_deg) {}
    [[nodiscard]] int Count() const { return n_yaw * n_pitch; }
    [[nodiscard]] double YawOffset(int j) const {
        const int y = j / n_pitch;
        return view_offset_deg * kDeg +
               (plan ? (y <= n_yaw / 2 ? y : y - n_yaw) * 15.0 * kDeg : 0.0);
    }
    [[nodiscard]] double PitchOffset(int j) const {
        return plan ? (j % n_pitch - 2) * 12.0 * kDeg : 0.0;
    }
};

// A careful operator aims the sensor at structure that pins the motion down (corners,
// furniture), not at a bare wall or an empty floor: a view is scored by the tracking
// observability of a low-resolution rendering. Saturated utility in [0, 2]: all six directions
// constrained, and the direction of travel (a walk past a bare wall or a desk front slides along
// it).
struct ViewScorer {
    const render::DepthRenderer& renderer;
    const LookAround& look;

    double operator()(const Eigen::Vector2d& p, double t, double yaw, double pitch_offset,
                      double travel, std::vector<Eigen::Vector3d>* points = nullptr) const {
        const Eigen::Isometry3d pose =
            CameraPose(p, look.Height(t), yaw, look.Pitch(t) + pitch_offset, 0.0);
        const Eigen::Vector3d motion =
            pose.linear().transpose() * Eigen::Vector3d(std::cos(travel), std::sin(travel), 0.0);
        const detail::ViewScore v = detail::ViewObservability(renderer, pose, 4.0, motion, points);
        // The worst direction of all six weighs three times the direction of travel: a view that
        // pins only the travel (walking towards a bare wall) still lets the tracker slide sideways.
        // A close-up counts only for its share of rays beyond 1 m.
        return (1.0 - v.near) * (1.5 * std::min(v.all, kGoodScore) / kGoodScore +
                                 0.5 * std::min(v.motion, kGoodMotion) / kGoodMotion);
    }
};

// With planning, the walk starts where some view direction is well constrained: the best of 8
// points spread round the walk from `s0`.
double ChooseStart(const ArcPath& path, double s0, const ViewCandidates& cand,
                   const ViewScorer& score) {
    double best = -1.0, start = s0;
    const double L = path.Length();
    for (int c = 0; c < 8; ++c) {
        const double sc = s0 + L * c / 8.0;
        const Eigen::Vector2d tg = path.Tangent(sc);
        for (int j = 0; j < cand.Count(); ++j) {
            const double h = std::atan2(tg.y(), tg.x());
            const double v =
                score(path.SmoothAt(sc), 0.0, h + cand.YawOffset(j) + score.look.Sweep(0.0),
                      cand.PitchOffset(j), h);
            if (v > best + 1e-12) {
                best = v;
                start = sc;
            }
        }
    }
    return start;
}

// The walking direction at each returned frame, low-passed and rate-limited at the sensor rate (a
// person turns smoothly even where the planned path has a kink), starting a few seconds before
// frame 0; fills traj.timestamps.
std::vector<double> WalkingHeadings(const ArcPath& path, const WalkClock& clock,
                                    const TrajectoryOptions& o, double slow, Trajectory& traj) {
    const double dt = 1.0 / o.fps, tau = 0.8 * slow, max_rate = 40.0 * kDeg / slow;
    const int warmup = static_cast<int>(4.0 * o.fps);
    Eigen::Vector2d dir = path.Tangent(clock.Arc(-warmup * dt));
    double heading = std::atan2(dir.y(), dir.x());
    const int64_t last = static_cast<int64_t>(o.frames - 1) * traj.frame_skip;
    std::vector<double> headings;
    for (int64_t step = -warmup; step <= last; ++step) {
        const double t = static_cast<double>(step) * dt;
        const Eigen::Vector2d target = path.Tangent(clock.Arc(t));
        double delta = std::remainder(std::atan2(target.y(), target.x()) - heading, kTwoPi);
        delta = std::clamp(delta * std::min(1.0, dt / tau), -max_rate * dt, max_rate * dt);
        heading += delta;
        if (step < 0 || step % traj.frame_skip != 0) continue;
        headings.push_back(heading);
        traj.timestamps.push_back(t);
    }
    return headings;
}

// Knots every 1 / knots_per_second s (x slow). Each candidate is scored at its knot; with one
// knot a second also half a knot either side (worst of the three). Finer knots see the views
// a turn sweeps through, which coarse knots left to interpolation (seed 7 of the coarse scans
// panned across a blank wall between two good views). The yaw may move 4 steps (60 deg) a
// second, rounded to whole steps per knot: one 15 deg step per knot at three knots a second;
// two steps there (90 deg/s) lost the track (seeds 3 and 7: 46 and 139 cm ATE).
struct KnotSchedule {
    int knot = 1;              ///< frames between two knots
    int max_yaw_steps = 1;     ///< per knot
    double knot_weight = 1.0;  ///< a knot's share of a second: the planner's sums stay per second
    std::vector<int> frames;   ///< the knots' frames, the last frame included

    KnotSchedule(const TrajectoryOptions& o, double slow, int frame_skip) {
        const int knot_1s =
            std::max(1, static_cast<int>(std::lround(1.0 * slow * o.fps / frame_skip)));
        knot = std::max(
            1, static_cast<int>(std::lround(static_cast<double>(knot_1s) / o.knots_per_second)));
        max_yaw_steps = std::max(1, static_cast<int>(std::lround(4.0 * knot / knot_1s)));
        knot_weight = static_cast<double>(knot) / knot_1s;
        for (int f = 0; f < o.frames; f += knot) frames.push_back(f);
        if (frames.back() != o.frames - 1) frames.push_back(o.frames - 1);
    }
};

// The inputs of detail::PlanKnots: each knot's candidates' observability and coverage cells.
// With `coarse` knots, the frames half a knot either side see a view too, blended with the
// neighbours' (and with the look-around): a candidate scores its worst of the three, so that a
// view that is good only at the knot's instant is not taken.
struct KnotScores {
    std::vector<double> obs;
    std::vector<std::vector<int64_t>> cells;
};

KnotScores ScoreKnots(const KnotSchedule& ks, bool coarse, const ViewCandidates& cand,
                      const ViewScorer& score, const ArcPath& path, const WalkClock& clock,
                      const Trajectory& traj, const std::vector<double>& headings,
                      const std::vector<double>& yaw_ref) {
    const size_t nk = ks.frames.size(), nc = static_cast<size_t>(cand.Count());
    const int frames = static_cast<int>(traj.timestamps.size());
    KnotScores out{std::vector<double>(nk * nc, 0.0), std::vector<std::vector<int64_t>>(nk * nc)};
    std::vector<Eigen::Vector3d> pts;
    for (size_t k = 0; k < nk; ++k) {
        const size_t f = static_cast<size_t>(ks.frames[k]);
        const double t = traj.timestamps[f], h = headings[f];
        const size_t before =
            coarse ? static_cast<size_t>(std::max(0, ks.frames[k] - ks.knot / 2)) : f;
        const size_t after =
            coarse ? static_cast<size_t>(std::min(frames - 1, ks.frames[k] + ks.knot / 2)) : f;
        for (size_t j = 0; j < nc; ++j) {
            const int jj = static_cast<int>(j);
            double worst = score(path.SmoothAt(clock.Arc(t)), t,
                                 yaw_ref[f] + cand.YawOffset(jj) + score.look.Sweep(t),
                                 cand.PitchOffset(jj), h, &pts);
            for (const size_t g : {before, after}) {
                if (g == f) continue;
                const double tg = traj.timestamps[g];
                worst =
                    std::min(worst, score(path.SmoothAt(clock.Arc(tg)), tg,
                                          yaw_ref[g] + cand.YawOffset(jj) + score.look.Sweep(tg),
                                          cand.PitchOffset(jj), headings[g]));
            }
            out.obs[k * nc + j] = worst;
            std::vector<int64_t>& c = out.cells[k * nc + j];
            for (const Eigen::Vector3d& q : pts) c.push_back(CellKey(q, kCoverCell));
            std::sort(c.begin(), c.end());
            c.erase(std::unique(c.begin(), c.end()), c.end());
        }
    }
    return out;
}

// The view offset per knot (yaw unwrapped, so that interpolation and smoothing turn the short way
// round) and pitch: at every knot the view takes one of the candidates (a bounded step in yaw and
// at most one in pitch from the last knot's). An operator keeps the sensor on structure that pins
// the motion down and points it at what is not scanned yet (detail::PlanKnots: observability to
// go, plus new 10 cm cells seen). The operator starts from rest: the knots of the first
// kRampSeconds keep the first view (an immediate pan of 2-3 deg a frame from a standing start let
// frame 1 trade the turn for a sideways shift); coarse knots keep no such rule.
void PlanKnotViews(const KnotSchedule& ks, bool coarse, const ViewCandidates& cand,
                   const KnotScores& scores, const Trajectory& traj,
                   std::vector<double>& knot_offset, std::vector<double>& knot_pitch) {
    const size_t nk = ks.frames.size();
    size_t still = 0;
    if (!coarse)
        while (still < nk && traj.timestamps[static_cast<size_t>(ks.frames[still])] < kRampSeconds)
            ++still;
    const std::vector<size_t> picks =
        detail::PlanKnots(scores.obs, scores.cells, nk, cand.n_yaw, cand.n_pitch,
                          /*yaw_wraps=*/true, ks.max_yaw_steps, ks.knot_weight, still);
    for (size_t k = 0; k < nk; ++k) {
        knot_offset[k] = cand.YawOffset(static_cast<int>(picks[k]));
        if (k > 0)
            knot_offset[k] =
                knot_offset[k - 1] + std::remainder(knot_offset[k] - knot_offset[k - 1], kTwoPi);
        knot_pitch[k] = cand.PitchOffset(static_cast<int>(picks[k]));
    }
}

// Per frame: piecewise linear between the knots' values.
std::vector<double> BetweenKnots(const KnotSchedule& ks, const std::vector<double>& value,
                                 int frames) {
    std::vector<double> out(static_cast<size_t>(frames));
    for (int f = 0; f < frames; ++f) {
        const size_t k = std::min(value.size() - 1, static_cast<size_t>(f / ks.knot));
        const size_t k1 = std::min(value.size() - 1, k + 1);
        const double span = std::max(1, ks.frames[k1] - ks.frames[k]);
        const double a = k1 == k ? 0.0 : std::clamp((f - ks.frames[k]) / span, 0.0, 1.0);
        out[static_cast<size_t>(f)] = (1 - a) * value[k] + a * value[k1];
    }
    return out;
}

// Gaussian smoothing (sigma half a knot, as is the rate-limited heading) so that the angular
// velocity changes gradually; a wider kernel blurred a knot's view into its neighbours' and left
// the frames between knots on views nobody chose.
class KnotSmoother {
  public:
    explicit KnotSmoother(int knot)
        : sigma_(0.5 * knot), radius_(static_cast<int>(std::ceil(3.0 * sigma_))) {}
    [[nodiscard]] double operator()(const std::vector<double>& x, int f) const {
        const int frames = static_cast<int>(x.size());
        double sum = 0.0, wsum = 0.0;
        for (int d = -radius_; d <= radius_; ++d) {
            const int g = std::clamp(f + d, 0, frames - 1);
            const double w = std::exp(-0.5 * d * d / (sigma_ * sigma_));
            sum += w * x[static_cast<size_t>(g)];
            wsum += w;
        }
        return sum / wsum;
    }

  private:
    double sigma_;
    int radius_;
};

}  // namespace

std::string WalkShapeName(WalkShape shape) {
    switch (shape) {
        case WalkShape::kPart:
            return "part";
        case WalkShape::kClosed:
            return "closed";
        case WalkShape::kAuto:
            break;
    }
    return "auto";
}

void TrajectoryOptions::Validate() const {
    auto fail = [](const char* f, double v, const char* b) {
        throw core::ConfigError(std::string("trajectory.") + f + " = " + std::to_string(v) + ": " +
                                b);
    };
    if (frames < 1) fail("frames", frames, "must be >= 1");
    if (!(fps > 0.0)) fail("fps", fps, "must be > 0");
    if (!(speed_mps > 0.0 && speed_mps <= 3.0)) fail("speed_mps", speed_mps, "must be in (0, 3]");
    if (!(min_height_m > 0.0)) fail("min_height_m", min_height_m, "must be > 0");
    if (!(max_height_m >= min_height_m))
        fail("max_height_m", max_height_m, "must be >= min_height_m");
    if (!(wall_clearance_m >= 0.1)) fail("wall_clearance_m", wall_clearance_m, "must be >= 0.1");
    if (!(object_clearance_m >= 0.05))
        fail("object_clearance_m", object_clearance_m, "must be >= 0.05");
    if (!(view_offset_deg >= -180.0 && view_offset_deg <= 180.0))
        fail("view_offset_deg", view_offset_deg, "must be in [-180, 180]");
    if (knots_per_second < 1 || knots_per_second > 10)
        fail("knots_per_second", knots_per_second, "must be in [1, 10]");
    if (max_frame_skip < 0) fail("max_frame_skip", max_frame_skip, "must be >= 0 (0: no cap)");
    if (!(yaw_sweep_deg >= 0.0 && yaw_sweep_deg <= 90.0))
        fail("yaw_sweep_deg", yaw_sweep_deg, "must be in [0, 90]");
}

Eigen::Matrix3d LookRotation(double yaw, double pitch, double roll) {
    const Eigen::Vector3d f(std::cos(pitch) * std::cos(yaw), std::cos(pitch) * std::sin(yaw),
                            std::sin(pitch));
    const Eigen::Vector3d right = f.cross(Eigen::Vector3d::UnitZ()).normalized();
    const Eigen::Vector3d down = f.cross(right);
    Eigen::Matrix3d R;
    R.col(0) = right;
    R.col(1) = down;
    R.col(2) = f;
    return Eigen::AngleAxisd(roll, f).toRotationMatrix() * R;
}

Trajectory MakeTrajectory(const Room& room, const TrajectoryOptions& o, uint64_t seed) {
    o.Validate();
    core::Rng rng(core::HashCombine(seed, 0x7472616A65637479ULL));
    const ArcPath path(ChooseWalk(room, o, rng));
    const double L = path.Length();
    Trajectory traj;
    traj.path_length_m = L;
    const double duration = L / o.speed_mps;
    // The frames cover kRoundFraction of the round: the skip is rounded and the walking speed
    // adjusted to it (by at most a third where the skip is >= 2; slower in rooms too small for
    // 300 frames). Flooring the skip alone would leave up to 40% of the round unwalked (a 5.1 m
    // round at skip 1 would cover 3 m). The walk stops short of its start: coming back to it with
    // centimetres of drift, frame-to-model tracking met the start's surfaces twice and jumped.
    traj.frame_skip =
        std::max(1, static_cast<int>(std::lround(kRoundFraction * duration * o.fps / o.frames)));
    // Big rooms: the stream is subsampled at most max_frame_skip times and the walk keeps its
    // speed, covering only part of the round. Frames 3-5 sensor frames apart (rounds of 9-19 m)
    // moved 5-6 cm and turned for seconds between views the tracker could follow: of seeds 40-55,
    // four of the six such scans failed the 2 cm ATE bound, two of the ten at a skip <= 2
    // (README, "SynthRooms").
    bool capped = o.max_frame_skip > 0 && traj.frame_skip > o.max_frame_skip;
    if (capped) traj.frame_skip = o.max_frame_skip;
    // Closed walks: as many whole rounds as the frames walk at the walking speed and the skip cap
    // (2 without a cap), at least one; the skip is rounded to them and the speed adjusted, so the
    // last frame stands where the first did.
    const bool closed = o.walk == WalkShape::kClosed ||
                        (o.walk == WalkShape::kAuto && o.frames >= kClosedWalkFrames);
    if (closed) {
        const int cap = o.max_frame_skip > 0 ? o.max_frame_skip : 2;
        const double natural = (o.frames - 1) * cap / o.fps * o.speed_mps;
        traj.rounds = std::max(1, static_cast<int>(std::lround(natural / L)));
        traj.frame_skip = std::clamp(
            static_cast<int>(std::lround(traj.rounds * L / o.speed_mps * o.fps / o.frames)), 1,
            cap);
        capped = false;
    }
    const double slow = std::max(1.0, traj.frame_skip / 2.0);
    const LookAround look(o, slow, rng);
    double s0 = rng.Uniform(0.0, L);
    const bool plan = o.plan_views && room.mesh.faces.rows() > 0;
    std::unique_ptr<render::DepthRenderer> renderer;
    if (plan) renderer = std::make_unique<render::DepthRenderer>(room.mesh);
    const ViewCandidates cand(plan, o.view_offset_deg);
    // World yaw: candidate j is the same compass direction at every knot, so the yaw-step bound
    // limits the camera's own turn and holding a view while the walk turns a corner costs
    // nothing. Relative to the heading a corner spent the step budget on following the walk:
    // seed 43 panned at 3.5 deg a frame across 16 blank frames.
    const bool world = plan && o.view_yaw == ViewYaw::kWorld;
    if (plan) s0 = ChooseStart(path, s0, cand, ViewScorer{*renderer, look});
    const double t_end = static_cast<double>(o.frames - 1) * traj.frame_skip * (1.0 / o.fps);
    const double covered = closed ? traj.rounds * L : kRoundFraction * L;
    const WalkClock clock{s0, capped ? o.speed_mps : covered / std::max(Warp(t_end), 1e-9)};
    traj.walked_length_m = clock.speed * Warp(t_end);
    const std::vector<double> headings = WalkingHeadings(path, clock, o, slow, traj);

    const int frames = o.frames;
    const KnotSchedule ks(o, slow, traj.frame_skip);
    traj.view_knot_frames = ks.knot;
    std::vector<double> knot_offset(ks.frames.size(), cand.YawOffset(0)),
        knot_pitch(ks.frames.size(), 0.0);
    // What the candidates' offsets are taken from at each frame: the first heading (world yaw) or
    // the frame's own.
    const double yaw0 = headings.front();
    const std::vector<double> yaw_ref =
        world ? std::vector<double>(headings.size(), yaw0) : headings;
    if (plan) {
        const bool coarse = o.knots_per_second == 1;
        const KnotScores scores = ScoreKnots(ks, coarse, cand, ViewScorer{*renderer, look}, path,
                                             clock, traj, headings, yaw_ref);
        PlanKnotViews(ks, coarse, cand, scores, traj, knot_offset, knot_pitch);
    }
    const std::vector<double> yaw_off = BetweenKnots(ks, knot_offset, frames);
    const std::vector<double> pitch_off = BetweenKnots(ks, knot_pitch, frames);
    const KnotSmoother smooth(ks.knot);
    for (int f = 0; f < frames; ++f) {
        const double t = traj.timestamps[static_cast<size_t>(f)];
        // The walk runs counter-clockwise, so the room's interior lies to the left.
        const double yaw =
            (world ? yaw0 : smooth(headings, f)) + smooth(yaw_off, f) + look.Sweep(t);
        const double pitch = look.Pitch(t) + smooth(pitch_off, f);
        traj.poses.push_back(
            CameraPose(path.SmoothAt(clock.Arc(t)), look.Height(t), yaw, pitch, look.Roll(t)));
    }
    return traj;
}

}  // namespace utto::synth

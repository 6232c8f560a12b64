#include <algorithm>
#include <cmath>

#include "room_context.hpp"
#include "utto/synth/labels.hpp"

namespace utto::synth::detail {
namespace {

constexpr double kWallThickness = 0.12;

Eigen::Isometry3d WallFrame(const Wall& w) {
    Eigen::Isometry3d f = Eigen::Isometry3d::Identity();
    f.linear().col(0) = Eigen::Vector3d(w.u.x(), w.u.y(), 0.0);
    f.linear().col(1) = Eigen::Vector3d(w.n.x(), w.n.y(), 0.0);
    f.linear().col(2) = Eigen::Vector3d::UnitZ();
    f.translation() = Eigen::Vector3d(w.a.x(), w.a.y(), 0.0);
    return f;
}

bool TryOpening(core::Rng& rng, Wall& wall, double width, double z0, double z1, double margin,
                bool door) {
    if (wall.length < width + 2.0 * margin) return false;
    for (int t = 0; t < 20; ++t) {
        const double s0 = rng.Uniform(margin, wall.length - width - margin);
        const bool clash = std::any_of(
            wall.openings.begin(), wall.openings.end(),
            [&](const Opening& o) { return s0 < o.s1 + margin && s0 + width > o.s0 - margin; });
        if (clash) continue;
        wall.openings.push_back(Opening{s0, s0 + width, z0, z1, door});
        return true;
    }
    return false;
}

void AddStructural(RoomContext& ctx, int label, const char* category, const Eigen::Vector3d& c,
                   const Eigen::Vector3d& size, double yaw) {
    RoomObject o;
    o.instance = ctx.next_instance;
    o.label = label;
    o.category = category;
    o.center = c;
    o.size = size;
    o.yaw = yaw;
    o.structural = true;
    ctx.room.objects.push_back(o);
    ++ctx.next_instance;
}

void DrawOpening(RoomContext& ctx, const Wall& w, const Opening& o) {
    MeshBuilder& mb = ctx.mb;
    const int label = o.door ? nyu40::kDoor : nyu40::kWindow;
    mb.SetLabel(label, ctx.next_instance);
    mb.SetFrame(WallFrame(w));
    const double T = kWallThickness, c = 0.06;
    using V3 = Eigen::Vector3d;
    const V3 X = V3::UnitX(), Y = V3::UnitY(), Z = V3::UnitZ();
    mb.AddQuad(V3(o.s0, 0, o.z0), -T * Y, (o.z1 - o.z0) * Z, X);
    mb.AddQuad(V3(o.s1, 0, o.z0), -T * Y, (o.z1 - o.z0) * Z, -X);
    mb.AddQuad(V3(o.s0, 0, o.z1), (o.s1 - o.s0) * X, -T * Y, -Z);
    mb.AddBox(V3(o.s0 - c, 0, o.z0), V3(o.s0, 0.015, o.z1 + c), o.z0 > 0);
    mb.AddBox(V3(o.s1, 0, o.z0), V3(o.s1 + c, 0.015, o.z1 + c), o.z0 > 0);
    mb.AddBox(V3(o.s0, 0, o.z1), V3(o.s1, 0.015, o.z1 + c));
    if (o.door) {
        mb.AddBox(V3(o.s0 + 0.005, -0.08, 0.0), V3(o.s1 - 0.005, -0.04, o.z1 - 0.005), false);
        mb.AddBox(V3(o.s1 - 0.12, -0.04, 0.98), V3(o.s1 - 0.06, 0.02, 1.02));
    } else {
        mb.AddQuad(V3(o.s0, 0, o.z0), (o.s1 - o.s0) * X, -T * Y, Z);
        mb.AddBox(V3(o.s0 - c, 0, o.z0 - 0.04), V3(o.s1 + c, 0.05, o.z0));
        mb.AddQuad(V3(o.s0, -0.07, o.z0), (o.s1 - o.s0) * X, (o.z1 - o.z0) * Z, Y);
        const double sm = 0.5 * (o.s0 + o.s1), zm = 0.5 * (o.z0 + o.z1);
        mb.AddBox(V3(sm - 0.02, -0.07, o.z0), V3(sm + 0.02, -0.04, o.z1));
        mb.AddBox(V3(o.s0, -0.07, zm - 0.02), V3(sm - 0.02, -0.04, zm + 0.02));
        mb.AddBox(V3(sm + 0.02, -0.07, zm - 0.02), V3(o.s1, -0.04, zm + 0.02));
    }
    mb.SetFrame(Eigen::Isometry3d::Identity());
    const double sm = 0.5 * (o.s0 + o.s1);
    const Eigen::Vector2d p = w.a + w.u * sm - w.n * (0.5 * T - 0.025);
    AddStructural(ctx, label, o.door ? "door" : "window", V3(p.x(), p.y(), 0.5 * (o.z0 + o.z1 + c)),
                  V3(o.s1 - o.s0 + 2 * c, T + 0.05, o.z1 - o.z0 + c + (o.door ? 0.0 : 0.04)),
                  YawFacing(w.n));
}

}  // namespace

std::vector<Eigen::Vector2d> DrawOutline(core::Rng& rng, RoomType type, double l_shape_probability,
                                         bool* l_shaped) {
    double lo = 3.0, hi = 5.5;
    switch (type) {
        case RoomType::kBedroom:
            lo = 3.0;
            hi = 5.5;
            break;
        case RoomType::kOffice:
            lo = 3.5;
            hi = 8.0;
            break;
        case RoomType::kLivingRoom:
            lo = 4.0;
            hi = 8.0;
            break;
        case RoomType::kKitchen:
            lo = 3.0;
            hi = 6.0;
            break;
        case RoomType::kBathroom:
            lo = 3.0;
            hi = 4.0;
            break;
    }
    const double W = rng.Uniform(lo, hi), D = rng.Uniform(lo, hi);
    *l_shaped =
        type != RoomType::kBathroom && W >= 4.5 && D >= 4.5 && rng.Chance(l_shape_probability);
    if (!*l_shaped) return {{0, 0}, {W, 0}, {W, D}, {0, D}};
    const double a = W * rng.Uniform(0.3, 0.45), b = D * rng.Uniform(0.3, 0.45);
    return {{0, 0}, {W, 0}, {W, D - b}, {W - a, D - b}, {W - a, D}, {0, D}};
}

void BuildShell(RoomContext& ctx, bool ceiling, double curtain_probability) {
    core::Rng& rng = ctx.rng;
    Room& room = ctx.room;
    auto& walls = ctx.layout.walls();
    const double H = room.height;
    const int nw = static_cast<int>(walls.size());
    // Openings: doors first (one, a second in big rooms), then windows on the longer walls.
    const int doors = 1 + (room.type != RoomType::kBathroom && rng.Chance(0.25) ? 1 : 0);
    for (int k = 0, t = 0; k < doors && t < 40; ++t) {
        const double width = rng.Uniform(0.8, 0.95);
        const double top = rng.Uniform(2.0, 2.1);  // before the wall: see RoomContext::rng
        const int wall = rng.Int(0, nw - 1);
        if (TryOpening(rng, walls[static_cast<size_t>(wall)], width, 0.0, top, 0.3, true)) ++k;
    }
    const bool bath = room.type == RoomType::kBathroom;
    const int windows = bath ? rng.Int(0, 1) : rng.Int(1, room.type == RoomType::kKitchen ? 2 : 3);
    for (int k = 0, t = 0; k < windows && t < 40; ++t) {
        const double width = bath ? rng.Uniform(0.5, 0.8) : rng.Uniform(0.7, 1.8);
        const double sill = bath ? rng.Uniform(1.2, 1.5) : rng.Uniform(0.7, 1.0);
        const double top =
            std::min(H - 0.25, sill + (bath ? rng.Uniform(0.5, 0.7) : rng.Uniform(1.0, 1.5)));
        if (TryOpening(rng, walls[static_cast<size_t>(rng.Int(0, nw - 1))], width, sill, top, 0.65,
                       false))
            ++k;
    }
    // Floor, ceiling and walls.
    std::vector<double> xs, ys;
    Eigen::Vector2d lo = room.outline[0], hi = room.outline[0];
    for (const auto& p : room.outline) {
        xs.push_back(p.x());
        ys.push_back(p.y());
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
    }
    const auto& outline = room.outline;
    auto inside = [&outline](double x, double y) { return InsidePolygon(outline, x, y); };
    const Eigen::Vector3d mid(0.5 * (lo.x() + hi.x()), 0.5 * (lo.y() + hi.y()), 0.0);
    const Eigen::Vector3d extent(hi.x() - lo.x(), hi.y() - lo.y(), 0.0);
    ctx.mb.SetLabel(nyu40::kFloor, ctx.next_instance);
    ctx.mb.AddRegion(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(),
                     xs, ys, inside, {}, Eigen::Vector3d::UnitZ());
    AddStructural(ctx, nyu40::kFloor, "floor", mid, extent, 0.0);
    if (ceiling) {
        ctx.mb.SetLabel(nyu40::kCeiling, ctx.next_instance);
        ctx.mb.AddRegion(Eigen::Vector3d(0, 0, H), Eigen::Vector3d::UnitX(),
                         Eigen::Vector3d::UnitY(), xs, ys, inside, {}, -Eigen::Vector3d::UnitZ());
        AddStructural(ctx, nyu40::kCeiling, "ceiling", mid + Eigen::Vector3d(0, 0, H), extent, 0.0);
    }
    for (const Wall& w : walls) {
        std::vector<Rect2> holes;
        for (const Opening& o : w.openings) holes.push_back(Rect2{o.s0, o.z0, o.s1, o.z1});
        ctx.mb.SetLabel(nyu40::kWall, ctx.next_instance);
        ctx.mb.AddRegion(Eigen::Vector3d(w.a.x(), w.a.y(), 0.0),
                         Eigen::Vector3d(w.u.x(), w.u.y(), 0.0), Eigen::Vector3d::UnitZ(),
                         {0.0, w.length}, {0.0, H}, nullptr, holes,
                         Eigen::Vector3d(w.n.x(), w.n.y(), 0.0));
        const Eigen::Vector2d c = 0.5 * (w.a + w.b);
        AddStructural(ctx, nyu40::kWall, "wall", Eigen::Vector3d(c.x(), c.y(), 0.5 * H),
                      Eigen::Vector3d(w.length, 0.0, H), YawFacing(w.n));
    }
    for (int wi = 0; wi < nw; ++wi) {
        for (const Opening& o : walls[static_cast<size_t>(wi)].openings) {
            DrawOpening(ctx, walls[static_cast<size_t>(wi)], o);
            if (o.door)
                ctx.layout.Occupy(ctx.layout.AgainstWall(wi, 0.5 * (o.s0 + o.s1), o.s1 - o.s0 + 0.3,
                                                         1.0, 0.0, o.z1 + 0.15, 0.0));
            else
                ctx.windows.push_back(WindowRef{wi, o});
        }
    }
    // Curtains hang beside windows, then the space in front of every window is reserved for
    // objects lower than its sill.
    for (const WindowRef& wr : ctx.windows) {
        if (!rng.Chance(curtain_probability)) continue;
        const Opening& o = wr.opening;
        const double top = std::min(H - 0.03, o.z1 + rng.Uniform(0.1, 0.25));
        const double bottom = rng.Chance(0.7) ? 0.02 : std::max(0.02, o.z0 - 0.15);
        Eigen::Vector3d size = SampleSize(Kind::kCurtain, rng);
        size.z() = top - bottom;
        for (double side : {-1.0, 1.0}) {
            const double s = side < 0 ? o.s0 - 0.07 - 0.5 * size.x() : o.s1 + 0.07 + 0.5 * size.x();
            ctx.AddIfFits(
                Kind::kCurtain,
                ctx.layout.AgainstWall(wr.wall, s, size.x(), size.y(), bottom, size.z(), 0.02),
                0.0);
        }
    }
    for (const WindowRef& wr : ctx.windows) {
        const Opening& o = wr.opening;
        ctx.layout.Occupy(ctx.layout.AgainstWall(wr.wall, 0.5 * (o.s0 + o.s1), o.s1 - o.s0 + 0.2,
                                                 0.45, o.z0 - 0.15, o.z1 - o.z0 + 0.3, 0.0));
    }
}

}  // namespace utto::synth::detail

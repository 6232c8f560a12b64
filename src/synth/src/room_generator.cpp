#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <set>

#include "room_context.hpp"
#include "utto/core/error.hpp"
#include "utto/synth/labels.hpp"

namespace utto::synth {
namespace detail {

int RoomContext::Add(Kind kind, const Pose2& pose, double z0, const Eigen::Vector3d& size) {
    const KindInfo& info = Info(kind);
    Eigen::Isometry3d frame = Eigen::Isometry3d::Identity();
    frame.translate(Eigen::Vector3d(pose.c.x(), pose.c.y(), z0));
    frame.rotate(Eigen::AngleAxisd(pose.yaw, Eigen::Vector3d::UnitZ()));
    mb.SetFrame(frame);
    mb.SetLabel(info.label, next_instance);
    ShelfLevels levels{next_instance, {}};
    BuildFurniture(kind, size, rng, mb, &levels.z);
    if (!levels.z.empty()) shelves.push_back(std::move(levels));
    mb.SetFrame(Eigen::Isometry3d::Identity());
    RoomObject o;
    o.instance = next_instance++;
    o.label = info.label;
    o.category = info.category;
    o.center = Eigen::Vector3d(pose.c.x(), pose.c.y(), z0 + 0.5 * size.z());
    o.size = size;
    o.yaw = pose.yaw;
    room.objects.push_back(o);
    return o.instance;
}

bool RoomContext::AddAgainstWall(Kind kind, double clearance, double z0, double gap, Pose2* placed,
                                 Eigen::Vector3d* size_out) {
    const Eigen::Vector3d size = size_out && size_out->z() > 0 ? *size_out : SampleSize(kind, rng);
    const auto pose =
        layout.PlaceAgainstWall(rng, size.x(), size.y(), z0, size.z(), gap, clearance);
    if (!pose) return false;
    Add(kind, *pose, z0, size);
    if (placed) *placed = *pose;
    if (size_out) *size_out = size;
    return true;
}

bool RoomContext::AddFree(Kind kind, double clearance, Pose2* placed, Eigen::Vector3d* size_out) {
    const Eigen::Vector3d size = SampleSize(kind, rng);
    const double q = 0.5 * std::numbers::pi;
    const auto pose =
        layout.PlaceFree(rng, size.x(), size.y(), size.z(), clearance, {0.0, q, 2 * q, 3 * q});
    if (!pose) return false;
    Add(kind, *pose, 0.0, size);
    if (placed) *placed = *pose;
    if (size_out) *size_out = size;
    return true;
}

bool RoomContext::AddIfFits(Kind kind, const Obb& box, double clearance) {
    if (!layout.Fits(box, clearance)) return false;
    layout.Occupy(box);
    Add(kind, Pose2{box.c, box.yaw, -1}, box.z0,
        Eigen::Vector3d(2 * box.half.x(), 2 * box.half.y(), box.z1 - box.z0));
    return true;
}

namespace {

Obb BoxAt(const Eigen::Vector2d& c, double yaw, const Eigen::Vector3d& size, double z0) {
    Obb b;
    b.c = c;
    b.yaw = yaw;
    b.half = Eigen::Vector2d(0.5 * size.x(), 0.5 * size.y());
    b.z0 = z0;
    b.z1 = z0 + size.z();
    return b;
}

/// A chair at distance `gap` in front of side `dir` (unit, world) of a box, facing the box.
void ChairFacing(RoomContext& ctx, Kind chair, const Eigen::Vector2d& anchor,
                 const Eigen::Vector2d& dir, double gap) {
    const Eigen::Vector3d size = SampleSize(chair, ctx.rng);
    const double jitter = ctx.rng.Uniform(-0.25, 0.25);
    const Eigen::Vector2d c = anchor + dir * (gap + 0.5 * size.y());
    ctx.AddIfFits(chair, BoxAt(c, YawFacing(-dir) + jitter, size, 0.0), 0.02);
}

void DiningSet(RoomContext& ctx, bool round, Kind chair) {
    Pose2 p;
    Eigen::Vector3d s = Eigen::Vector3d::Zero();
    if (!ctx.AddFree(round ? Kind::kRoundTable : Kind::kTable, 0.75, &p, &s)) return;
    if (round) {
        const int n = ctx.rng.Int(2, 4);
        const double a0 = ctx.rng.Uniform(0.0, 2.0 * std::numbers::pi);
        for (int k = 0; k < n; ++k) {
            const double a = a0 + 2.0 * std::numbers::pi * k / n;
            const Eigen::Vector2d dir(std::cos(a), std::sin(a));
            ChairFacing(ctx, chair, p.c + dir * 0.5 * s.x(), dir, 0.08);
        }
        return;
    }
    const int per_side = s.x() > 1.5 ? 2 : 1;
    for (double side : {-1.0, 1.0}) {
        for (int k = 0; k < per_side; ++k) {
            const double x = per_side == 1 ? 0.0 : (k == 0 ? -0.25 : 0.25) * s.x();
            const Eigen::Vector2d dir = Rot(p.yaw, 0.0, side);
            ChairFacing(ctx, chair, p.c + Rot(p.yaw, x, side * 0.5 * s.y()), dir, 0.08);
        }
    }
    if (ctx.rng.Chance(0.4))
        ChairFacing(ctx, chair, p.c + Rot(p.yaw, 0.5 * s.x(), 0.0), Rot(p.yaw, 1.0, 0.0), 0.08);
}

void DeskSet(RoomContext& ctx, Kind chair) {
    Pose2 p;
    Eigen::Vector3d s = Eigen::Vector3d::Zero();
    if (!ctx.AddAgainstWall(Kind::kDesk, 0.05, 0.0, 0.01, &p, &s)) return;
    const Eigen::Vector2d front = Rot(p.yaw, 0.0, 1.0);
    ChairFacing(ctx, chair,
                p.c + front * 0.5 * s.y() + Rot(p.yaw, ctx.rng.Uniform(-0.2, 0.2) * s.x(), 0.0),
                front, 0.1);
}

void Pictures(RoomContext& ctx, int n) {
    for (int k = 0; k < n; ++k) {
        const Eigen::Vector3d s = SampleSize(Kind::kPicture, ctx.rng);
        Eigen::Vector3d size = s;
        ctx.AddAgainstWall(Kind::kPicture, 0.05, ctx.rng.Uniform(1.45, 1.65) - 0.5 * s.z(), 0.005,
                           nullptr, &size);
    }
}

void KitchenRun(RoomContext& ctx, bool with_sink) {
    core::Rng& rng = ctx.rng;
    const double L = rng.Uniform(1.6, 3.2), depth = 0.62;
    const auto pose = ctx.layout.PlaceAgainstWall(rng, L, depth, 0.0, 0.9, 0.01, 0.05);
    if (!pose) return;
    const double yaw = pose->yaw;
    double x = -0.5 * L;
    while (L * 0.5 - x > 0.3) {
        double w = rng.Uniform(0.4, 0.8);
        if (0.5 * L - x - w < 0.35) w = 0.5 * L - x;
        const Eigen::Vector3d size(w - 0.004, 0.58, 0.86);
        ctx.Add(Kind::kKitchenCabinet, Pose2{pose->c + Rot(yaw, x + 0.5 * w, -0.02), yaw, -1}, 0.0,
                size);
        x += w;
    }
    ctx.Add(Kind::kCounterTop, *pose, 0.86, Eigen::Vector3d(L, depth, 0.04));
    if (with_sink) {
        const Eigen::Vector3d s = SampleSize(Kind::kKitchenSink, rng);
        const double sx = rng.Uniform(-0.5 * L + 0.05 + 0.5 * s.x(), 0.5 * L - 0.05 - 0.5 * s.x());
        ctx.Add(Kind::kKitchenSink, Pose2{pose->c + Rot(yaw, sx, -0.02), yaw, -1}, 0.9, s);
    }
    // Wall cabinets above the counter where no window is in the way.
    if (rng.Chance(0.7)) {
        const int units = std::max(1, static_cast<int>(L / 0.6));
        const double uw = L / units;
        for (int k = 0; k < units; ++k) {
            const Eigen::Vector3d size(uw - 0.004, 0.34, rng.Uniform(0.65, 0.72));
            const Eigen::Vector2d c =
                pose->c + Rot(yaw, -0.5 * L + (k + 0.5) * uw, -0.5 * depth + 0.005 + 0.17);
            ctx.AddIfFits(Kind::kWallCabinet, BoxAt(c, yaw, size, 1.45), 0.0);
        }
    }
    // A refrigerator at one end of the run when there is room.
    const Eigen::Vector3d f = SampleSize(Kind::kRefrigerator, rng);
    for (double side : {1.0, -1.0}) {
        const Eigen::Vector2d c =
            pose->c + Rot(yaw, side * (0.5 * L + 0.03 + 0.5 * f.x()), 0.5 * (f.y() - depth));
        if (ctx.AddIfFits(Kind::kRefrigerator, BoxAt(c, yaw, f, 0.0), 0.02)) return;
    }
    Eigen::Vector3d size = f;
    ctx.AddAgainstWall(Kind::kRefrigerator, 0.05, 0.0, 0.02, nullptr, &size);
}

void Furnish(RoomContext& ctx) {
    core::Rng& rng = ctx.rng;
    const double area = [&] {
        double a = 0.0;
        const auto& o = ctx.room.outline;
        for (size_t i = 0; i < o.size(); ++i) {
            const auto& p = o[i];
            const auto& q = o[(i + 1) % o.size()];
            a += p.x() * q.y() - q.x() * p.y();
        }
        return 0.5 * a;
    }();
    auto maybe = [&](double p, auto&& fn) {
        if (rng.Chance(p)) fn();
    };
    switch (ctx.room.type) {
        case RoomType::kBedroom:
            ctx.AddAgainstWall(Kind::kBed, 0.1);
            ctx.AddAgainstWall(rng.Chance(0.6) ? Kind::kWardrobe : Kind::kCabinet);
            maybe(0.6, [&] { ctx.AddAgainstWall(Kind::kCabinet); });
            maybe(0.5, [&] { DeskSet(ctx, rng.Chance(0.5) ? Kind::kOfficeChair : Kind::kChair); });
            maybe(0.4, [&] { ctx.AddAgainstWall(Kind::kBookshelf); });
            maybe(0.25, [&] { ctx.AddFree(Kind::kOttoman, 0.5); });
            maybe(0.3, [&] { ctx.AddAgainstWall(Kind::kTrashCan); });
            Pictures(ctx, rng.Int(1, 3));
            break;
        case RoomType::kOffice: {
            const int desks = std::clamp(static_cast<int>(area / 7.0), 1, 4);
            for (int k = 0; k < desks; ++k) DeskSet(ctx, Kind::kOfficeChair);
            ctx.AddAgainstWall(Kind::kBookshelf);
            maybe(0.5, [&] { ctx.AddAgainstWall(Kind::kBookshelf); });
            ctx.AddAgainstWall(Kind::kFileCabinet);
            maybe(0.5, [&] { ctx.AddAgainstWall(Kind::kCabinet); });
            if (area > 22.0) maybe(0.7, [&] { DiningSet(ctx, rng.Chance(0.4), Kind::kChair); });
            maybe(0.3, [&] { ctx.AddAgainstWall(Kind::kSofa, 0.1); });
            ctx.AddAgainstWall(Kind::kTrashCan);
            Pictures(ctx, rng.Int(0, 2));
            break;
        }
        case RoomType::kLivingRoom: {
            Pose2 p;
            Eigen::Vector3d s = Eigen::Vector3d::Zero();
            if (ctx.AddAgainstWall(Kind::kSofa, 0.1, 0.0, 0.02, &p, &s)) {
                const Eigen::Vector3d ct = SampleSize(Kind::kCoffeeTable, rng);
                const Eigen::Vector2d c =
                    p.c + Rot(p.yaw, 0.0, 0.5 * s.y() + rng.Uniform(0.35, 0.5) + 0.5 * ct.y());
                ctx.AddIfFits(Kind::kCoffeeTable, BoxAt(c, p.yaw, ct, 0.0), 0.05);
            }
            for (int k = rng.Int(0, 2); k > 0; --k) ctx.AddAgainstWall(Kind::kArmchair, 0.1);
            maybe(0.4, [&] { ctx.AddAgainstWall(Kind::kSofa, 0.1); });
            ctx.AddAgainstWall(Kind::kTvStand);
            maybe(0.6, [&] { ctx.AddAgainstWall(Kind::kBookshelf); });
            maybe(0.5, [&] { ctx.AddAgainstWall(Kind::kCabinet); });
            if (area > 25.0) maybe(0.5, [&] { DiningSet(ctx, rng.Chance(0.5), Kind::kChair); });
            maybe(0.3, [&] { ctx.AddFree(Kind::kOttoman, 0.5); });
            Pictures(ctx, rng.Int(1, 3));
            break;
        }
        case RoomType::kKitchen:
            KitchenRun(ctx, true);
            maybe(0.4, [&] { KitchenRun(ctx, false); });
            maybe(0.8, [&] { DiningSet(ctx, rng.Chance(0.5), Kind::kChair); });
            maybe(0.6, [&] { ctx.AddAgainstWall(Kind::kTrashCan); });
            maybe(0.3, [&] { ctx.AddAgainstWall(Kind::kCabinet); });
            Pictures(ctx, rng.Int(0, 1));
            break;
        case RoomType::kBathroom: {
            Pose2 p;
            Eigen::Vector3d s = Eigen::Vector3d::Zero();
            if (ctx.AddAgainstWall(Kind::kBathtub, 0.05, 0.0, 0.01, &p, &s) && rng.Chance(0.85)) {
                Eigen::Vector3d cs = SampleSize(Kind::kShowerCurtain, rng);
                cs.x() = s.x() - 0.02;
                cs.z() = std::min(cs.z(), ctx.room.height - 0.7);
                const Eigen::Vector2d c = p.c + Rot(p.yaw, 0.0, 0.5 * s.y() - 0.1);
                ctx.AddIfFits(Kind::kShowerCurtain, BoxAt(c, p.yaw, cs, s.z() + 0.1), 0.0);
            }
            ctx.AddAgainstWall(Kind::kToilet, 0.15);
            Eigen::Vector3d v = Eigen::Vector3d::Zero();
            if (rng.Chance(0.5) && ctx.AddAgainstWall(Kind::kVanity, 0.1, 0.0, 0.01, &p, &v)) {
                Eigen::Vector3d ss = SampleSize(Kind::kKitchenSink, rng);
                ss.x() = std::min(ss.x(), v.x() - 0.1);
                ss.y() = std::min(ss.y(), v.y() - 0.06);
                ss.z() = 0.25;
                ctx.Add(Kind::kKitchenSink, Pose2{p.c + Rot(p.yaw, 0.0, -0.02), p.yaw, -1}, v.z(),
                        ss);
            } else {
                ctx.AddAgainstWall(Kind::kBathSink, 0.1);
            }
            maybe(0.4, [&] { ctx.AddAgainstWall(Kind::kCabinet); });
            maybe(0.3, [&] { ctx.AddAgainstWall(Kind::kWashingMachine); });
            maybe(0.5, [&] { ctx.AddAgainstWall(Kind::kTrashCan); });
            Pictures(ctx, rng.Chance(0.3) ? 1 : 0);
            break;
        }
    }
    // Radiators under some windows.
    for (const WindowRef& wr : ctx.windows) {
        if (!rng.Chance(0.3)) continue;
        const Eigen::Vector3d s = SampleSize(Kind::kRadiator, rng);
        const double sm = 0.5 * (wr.opening.s0 + wr.opening.s1);
        if (wr.opening.z0 - 0.15 < 0.12 + s.z()) continue;
        ctx.AddIfFits(Kind::kRadiator,
                      ctx.layout.AgainstWall(wr.wall, sm, s.x(), s.y(), 0.12, s.z(), 0.03), 0.0);
    }
}

/// Glass, screens and mirrors are specular; steel fridges and sinks now and then; of the rest
/// of the furniture about one piece in eight is dark (office chairs: two in five).
void DrawMaterials(Room& room, core::Rng& rng) {
    for (RoomObject& o : room.objects) {
        const double u = rng.Unit();
        const bool glass = o.label == nyu40::kWindow || o.category == "monitor" ||
                           o.category == "tv" || o.label == nyu40::kMirror;
        const bool steel =
            (o.label == nyu40::kRefrigerator && u < 0.3) || (o.label == nyu40::kSink && u < 0.5);
        if (glass || steel)
            o.material = Material::kSpecular;
        else if (!o.structural && u < (o.category == "office chair" ? 0.4 : 0.12))
            o.material = Material::kDark;
    }
}

int CountOtherClasses(const Room& room) {
    std::set<int> labels;
    for (const RoomObject& o : room.objects) {
        if (nyu40::IsScanNet20(o.label) && o.label != nyu40::kWall && o.label != nyu40::kFloor)
            labels.insert(o.label);
    }
    return static_cast<int>(labels.size());
}

Room Attempt(const RoomOptions& options, uint64_t seed, int* other_classes) {
    core::Rng rng(seed);
    Room room;
    room.seed = options.seed;
    constexpr std::array<RoomType, 5> kTypes = {RoomType::kBedroom, RoomType::kOffice,
                                                RoomType::kLivingRoom, RoomType::kKitchen,
                                                RoomType::kBathroom};
    // The type depends on the seed only, never on the attempt.
    core::Rng type_rng(core::Mix64(options.seed ^ 0x7970655F726F6F6DULL));
    room.type = options.type ? *options.type : kTypes[static_cast<size_t>(type_rng.Int(0, 4))];
    room.outline = DrawOutline(rng, room.type, options.l_shape_probability, &room.l_shaped);
    room.height = rng.Uniform(2.5, 3.0);
    room.has_ceiling = rng.Chance(options.ceiling_probability);
    MeshBuilder mb(options.max_edge_m);
    Layout layout(room.outline);
    RoomContext ctx{rng, mb, layout, room, 1, {}, {}};
    const double curtains = room.type == RoomType::kBedroom || room.type == RoomType::kLivingRoom
                                ? 0.9
                            : room.type == RoomType::kBathroom ? 0.0
                                                               : 0.3;
    BuildShell(ctx, room.has_ceiling, curtains);
    Furnish(ctx);
    // Counted before the text items (a poster is a picture): they never decide the layout.
    *other_classes = CountOtherClasses(room);
    room.generator = options.generator;
    if (options.generator >= 2 && *other_classes >= options.min_other_classes) {
        core::Rng clutter_rng(core::HashCombine(options.seed, 0x636C75747465725FULL));
        AddClutter(ctx, clutter_rng);
        core::Rng material_rng(core::HashCombine(options.seed, 0x6D6174657269616CULL));
        DrawMaterials(room, material_rng);
    }
    if (options.text_items > 0 && *other_classes >= options.min_other_classes) {
        core::Rng text_rng(core::HashCombine(options.seed, 0x746578745F697465ULL));
        AddTextItems(ctx, options.text_items, 1e-3 * options.text_relief_mm, text_rng);
    }
    room.mesh = mb.Build();
    return room;
}

}  // namespace
}  // namespace detail

std::string_view RoomTypeName(RoomType type) {
    switch (type) {
        case RoomType::kBedroom:
            return "bedroom";
        case RoomType::kOffice:
            return "office";
        case RoomType::kLivingRoom:
            return "living_room";
        case RoomType::kKitchen:
            return "kitchen";
        case RoomType::kBathroom:
            return "bathroom";
    }
    return "bedroom";
}

std::string_view MaterialName(Material material) {
    switch (material) {
        case Material::kMatte:
            return "matte";
        case Material::kDark:
            return "dark";
        case Material::kSpecular:
            return "specular";
    }
    return "matte";
}

std::vector<Material> InstanceMaterials(const Room& room) {
    int n = 0;
    for (const RoomObject& o : room.objects) n = std::max(n, o.instance);
    std::vector<Material> m(static_cast<size_t>(n) + 1, Material::kMatte);
    for (const RoomObject& o : room.objects) m[static_cast<size_t>(o.instance)] = o.material;
    return m;
}

std::optional<RoomType> ParseRoomType(std::string_view name) {
    for (RoomType t : {RoomType::kBedroom, RoomType::kOffice, RoomType::kLivingRoom,
                       RoomType::kKitchen, RoomType::kBathroom}) {
        if (RoomTypeName(t) == name) return t;
    }
    return std::nullopt;
}

void RoomOptions::Validate() const {
    if (!(max_edge_m >= 0.01 && max_edge_m <= 10.0))
        throw core::ConfigError("room.max_edge_m = " + std::to_string(max_edge_m) +
                                ": must be in [0.01, 10]");
    if (!(ceiling_probability >= 0.0 && ceiling_probability <= 1.0))
        throw core::ConfigError("room.ceiling_probability = " +
                                std::to_string(ceiling_probability) + ": must be in [0, 1]");
    if (!(l_shape_probability >= 0.0 && l_shape_probability <= 1.0))
        throw core::ConfigError("room.l_shape_probability = " +
                                std::to_string(l_shape_probability) + ": must be in [0, 1]");
    if (min_other_classes < 0 || min_other_classes > 8)
        throw core::ConfigError("room.min_other_classes = " + std::to_string(min_other_classes) +
                                ": must be in [0, 8]");
    if (generator < 1 || generator > kLatestGenerator)
        throw core::ConfigError("room.generator = " + std::to_string(generator) +
                                ": must be 1 or " + std::to_string(kLatestGenerator));
    if (text_items < 0 || text_items > 50)
        throw core::ConfigError("room.text_items = " + std::to_string(text_items) +
                                ": must be in [0, 50]");
    if (!(text_relief_mm >= 0.0 && text_relief_mm <= 50.0))
        throw core::ConfigError("room.text_relief_mm = " + std::to_string(text_relief_mm) +
                                ": must be in [0, 50]");
}

Room GenerateRoom(const RoomOptions& options) {
    options.Validate();
    constexpr int kMaxAttempts = 32;
    Room best;
    int best_count = -1;
    for (int attempt = 0; attempt < kMaxAttempts; ++attempt) {
        const uint64_t seed = attempt == 0
                                  ? core::Mix64(options.seed)
                                  : core::HashCombine(options.seed, static_cast<uint64_t>(attempt));
        int count = 0;
        Room room = detail::Attempt(options, seed, &count);
        room.attempts = attempt + 1;
        if (count >= options.min_other_classes) return room;
        if (count > best_count) {
            best_count = count;
            best = std::move(room);
        }
    }
    throw core::Error("synth: seed " + std::to_string(options.seed) + ": no layout with " +
                      std::to_string(options.min_other_classes) +
                      " ScanNet20 classes besides wall and floor in " +
                      std::to_string(kMaxAttempts) + " attempts (best " +
                      std::to_string(best_count) + ")");
}

}  // namespace utto::synth

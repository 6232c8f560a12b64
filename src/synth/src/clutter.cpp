// Generator 2's clutter: what real indoor scans hold besides the ScanNet20 furniture. ScanNet's
// label table (scannetv2-labels.combined.tsv) counts, after wall, chair, door and floor, books
// (1996 instances), "object" (1314), tables, trash cans, pillows, pictures, cabinets, boxes (804),
// monitors (765), desks, shelves, towels, backpacks, lamps, clothes, mirrors, plants, whiteboards,
// shoes, keyboards, bottles, nightstands, stools, televisions, dressers, computer towers...
// Each thing here carries the NYU40 id that table gives its category. They stand on the tops of
// tables, desks, counters, cabinets and shelves, on the floor against walls and hang on walls,
// and never interpenetrate the furniture, the openings' reserved space or each other.
#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <numbers>

#include "room_context.hpp"
#include "utto/synth/labels.hpp"

namespace utto::synth::detail {
namespace {

using V3 = Eigen::Vector3d;

/// A size (x, y, z) uniform in the given ranges. The draws are statements of their own, z first
/// (the order GCC evaluated them in when they were one constructor's arguments, which C++ leaves
/// to the compiler): the rooms do not depend on it.
V3 DrawSize(core::Rng& rng, double x0, double x1, double y0, double y1, double z0, double z1) {
    const double z = rng.Uniform(z0, z1);
    const double y = rng.Uniform(y0, y1);
    const double x = rng.Uniform(x0, x1);
    return {x, y, z};
}

/// Two draws for (x, fixed y, z), z first as DrawSize.
V3 DrawXZ(core::Rng& rng, double x0, double x1, double y, double z0, double z1) {
    const double z = rng.Uniform(z0, z1);
    const double x = rng.Uniform(x0, x1);
    return {x, y, z};
}

/// Draws in the thing's local frame (x across, y front, z up, base at 0) into its box.
using Builder = std::function<void(MeshBuilder&)>;

struct Clutter {
    RoomContext& ctx;
    core::Rng& rng;
    std::vector<Obb> placed;  ///< every clutter box so far, world frame

    void Emit(int label, const char* category, const Eigen::Vector2d& c, double yaw, double z0,
              const V3& size, const Builder& build) {
        Eigen::Isometry3d frame = Eigen::Isometry3d::Identity();
        frame.translate(V3(c.x(), c.y(), z0));
        frame.rotate(Eigen::AngleAxisd(yaw, V3::UnitZ()));
        ctx.mb.SetFrame(frame);
        ctx.mb.SetLabel(label, ctx.next_instance);
        build(ctx.mb);
        ctx.mb.SetFrame(Eigen::Isometry3d::Identity());
        RoomObject o;
        o.instance = ctx.next_instance++;
        o.label = label;
        o.category = category;
        o.center = V3(c.x(), c.y(), z0 + 0.5 * size.z());
        o.size = size;
        o.yaw = yaw;
        ctx.room.objects.push_back(o);
        const Obb b = ObjectBox(o);
        placed.push_back(b);
        // Occupied for what comes after the clutter (text items on walls and tops); the clutter's
        // own tests already keep clear of every earlier box, so this changes none of it.
        ctx.layout.Occupy(b);
    }

    /// Free of furniture (but `except`), of other clutter and, with `check_layout`, of the
    /// layout's occupied space and the outline.
    [[nodiscard]] bool Free(const Obb& box, int except, bool check_layout) const {
        if (check_layout && !ctx.layout.Fits(box, 0.0)) return false;
        for (const RoomObject& o : ctx.room.objects) {
            if (o.instance == except || o.label == nyu40::kFloor || o.label == nyu40::kWall ||
                o.label == nyu40::kCeiling)
                continue;
            if (Overlap(box, ObjectBox(o), 0.0)) return false;
        }
        for (const Obb& p : placed) {
            if (Overlap(box, p, 0.01)) return false;
        }
        return true;
    }
};

// ---- builders: each stays inside [-w/2, w/2] x [-d/2, d/2] x [0, h] ----

void Box(MeshBuilder& mb, double x0, double y0, double z0, double x1, double y1, double z1) {
    mb.AddBox(V3(x0, y0, z0), V3(x1, y1, z1), z0 > 1e-6);
}

Builder Solid(const V3& s) {
    return [s](MeshBuilder& mb) {
        Box(mb, -0.5 * s.x(), -0.5 * s.y(), 0.0, 0.5 * s.x(), 0.5 * s.y(), s.z());
    };
}

/// Books lying in a stack, each a little smaller than the box and shifted.
Builder BookStack(const V3& s, core::Rng& rng) {
    const int n = std::max(1, static_cast<int>(s.z() / 0.035));
    std::vector<std::array<double, 5>> books;  // w, d, thickness, dx, dy
    for (int k = 0; k < n; ++k) {
        const double w = s.x() * rng.Uniform(0.8, 1.0);
        const double d = s.y() * rng.Uniform(0.8, 1.0);
        const double dx = (s.x() - w) * rng.Uniform(-0.5, 0.5);
        const double dy = (s.y() - d) * rng.Uniform(-0.5, 0.5);
        books.push_back({w, d, s.z() / n, dx, dy});
    }
    return [books](MeshBuilder& mb) {
        double z = 0.0;
        for (const auto& b : books) {
            Box(mb, b[3] - 0.5 * b[0], b[4] - 0.5 * b[1], z, b[3] + 0.5 * b[0], b[4] + 0.5 * b[1],
                z + b[2] - 0.002);
            z += b[2];
        }
    };
}

/// Books standing in a row along x across the box's width, backs to -y, some gaps.
Builder BookRow(const V3& s, core::Rng& rng) {
    std::vector<std::array<double, 4>> books;  // x0, x1, depth, height
    double x = -0.5 * s.x();
    const double end = 0.5 * s.x();
    while (x < end - 0.015) {
        const double w = std::min(rng.Uniform(0.015, 0.055), end - x);
        const double d = s.y() * rng.Uniform(0.65, 1.0);
        const double h = s.z() * rng.Uniform(0.6, 1.0);
        books.push_back({x, x + w - 0.002, d, h});
        x += w;
        if (rng.Chance(0.08)) x += rng.Uniform(0.02, 0.12);
    }
    return [books, s](MeshBuilder& mb) {
        for (const auto& b : books)
            Box(mb, b[0], -0.5 * s.y(), 0.0, b[1], -0.5 * s.y() + b[2], b[3]);
    };
}

Builder Monitor(const V3& s) {
    return [s](MeshBuilder& mb) {
        const double w = s.x(), d = s.y(), h = s.z();
        Box(mb, -0.11, -0.5 * d, 0.0, 0.11, 0.5 * d, 0.015);
        Box(mb, -0.025, -0.5 * d + 0.02, 0.015, 0.025, -0.5 * d + 0.05, 0.12);
        Box(mb, -0.5 * w, -0.5 * d + 0.05, 0.08, 0.5 * w, -0.5 * d + 0.08, h);
    };
}

Builder Laptop(const V3& s) {
    return [s](MeshBuilder& mb) {
        Box(mb, -0.5 * s.x(), -0.5 * s.y(), 0.0, 0.5 * s.x(), 0.5 * s.y(), 0.02);
        Box(mb, -0.5 * s.x(), -0.5 * s.y(), 0.02, 0.5 * s.x(), -0.5 * s.y() + 0.012, s.z());
    };
}

Builder Lamp(const V3& s) {
    return [s](MeshBuilder& mb) {
        const double r = 0.5 * std::min(s.x(), s.y()), h = s.z();
        mb.AddCylinder(0.0, 0.0, 0.55 * r, 0.0, 0.025, 12);
        mb.AddCylinder(0.0, 0.0, 0.012, 0.025, 0.62 * h, 8);
        mb.AddCylinder(0.0, 0.0, r, 0.62 * h, h, 16);
    };
}

Builder Bottle(const V3& s) {
    return [s](MeshBuilder& mb) {
        const double r = 0.5 * std::min(s.x(), s.y());
        mb.AddCylinder(0.0, 0.0, r, 0.0, 0.72 * s.z(), 12);
        mb.AddCylinder(0.0, 0.0, 0.4 * r, 0.72 * s.z(), s.z(), 8);
    };
}

Builder Cylinder(const V3& s) {
    return [s](MeshBuilder& mb) {
        mb.AddCylinder(0.0, 0.0, 0.5 * std::min(s.x(), s.y()), 0.0, s.z(), 14);
    };
}

/// A pot with a clump of foliage: upright cylinders of random size and offset above it.
Builder Plant(const V3& s, core::Rng& rng) {
    const double r = 0.5 * std::min(s.x(), s.y());
    const int leaves = rng.Int(4, 8);
    std::vector<std::array<double, 5>> clumps;  // x, y, radius, z0, z1
    for (int k = 0; k < leaves; ++k) {
        const double cr = r * rng.Uniform(0.25, 0.5);
        const double a = rng.Uniform(0.0, 2.0 * std::numbers::pi);
        const double off = (r - cr) * rng.Unit();
        const double z0 = s.z() * rng.Uniform(0.3, 0.55);
        const double z1 = s.z() * rng.Uniform(0.75, 1.0);
        clumps.push_back({off * std::cos(a), off * std::sin(a), cr, z0, z1});
    }
    return [r, s, clumps](MeshBuilder& mb) {
        mb.AddCylinder(0.0, 0.0, 0.6 * r, 0.0, 0.35 * s.z(), 14);
        for (const auto& c : clumps) mb.AddCylinder(c[0], c[1], c[2], c[3], c[4], 8);
    };
}

Builder Television(const V3& s) {
    return [s](MeshBuilder& mb) {
        const double w = s.x(), d = s.y(), h = s.z();
        Box(mb, -0.2 * w, -0.5 * d, 0.0, 0.2 * w, 0.5 * d, 0.02);
        Box(mb, -0.04, -0.02, 0.02, 0.04, 0.02, 0.08);
        Box(mb, -0.5 * w, -0.03, 0.06, 0.5 * w, 0.03, h);
    };
}

Builder Microwave(const V3& s) {
    return [s](MeshBuilder& mb) {
        Box(mb, -0.5 * s.x(), -0.5 * s.y(), 0.0, 0.5 * s.x(), 0.5 * s.y() - 0.015, s.z());
        Box(mb, 0.3 * s.x(), 0.5 * s.y() - 0.015, 0.1 * s.z(), 0.34 * s.x(), 0.5 * s.y(),
            0.9 * s.z());
    };
}

Builder Backpack(const V3& s) {
    return [s](MeshBuilder& mb) {
        Box(mb, -0.5 * s.x(), -0.5 * s.y(), 0.0, 0.5 * s.x(), 0.2 * s.y(), 0.92 * s.z());
        Box(mb, -0.4 * s.x(), 0.2 * s.y(), 0.05, 0.4 * s.x(), 0.5 * s.y(), 0.5 * s.z());
        Box(mb, -0.15 * s.x(), -0.5 * s.y(), 0.92 * s.z(), 0.15 * s.x(), -0.5 * s.y() + 0.05,
            s.z());
    };
}

Builder Shoes(const V3& s) {
    return [s](MeshBuilder& mb) {
        const double w = 0.45 * s.x();
        Box(mb, -0.5 * s.x(), -0.5 * s.y(), 0.0, -0.5 * s.x() + w, 0.5 * s.y(), 0.5 * s.z());
        Box(mb, -0.5 * s.x(), -0.5 * s.y(), 0.5 * s.z(), -0.5 * s.x() + w, -0.1 * s.y(), s.z());
        Box(mb, 0.5 * s.x() - w, -0.5 * s.y(), 0.0, 0.5 * s.x(), 0.5 * s.y(), 0.5 * s.z());
        Box(mb, 0.5 * s.x() - w, -0.5 * s.y(), 0.5 * s.z(), 0.5 * s.x(), -0.1 * s.y(), s.z());
    };
}

Builder Suitcase(const V3& s) {
    return [s](MeshBuilder& mb) {
        const double body = s.z() - 0.1;
        Box(mb, -0.5 * s.x(), -0.5 * s.y(), 0.0, 0.5 * s.x(), 0.5 * s.y(), body);
        Box(mb, -0.12, -0.02, body, -0.1, 0.02, s.z() - 0.02);
        Box(mb, 0.1, -0.02, body, 0.12, 0.02, s.z() - 0.02);
        Box(mb, -0.12, -0.02, s.z() - 0.02, 0.12, 0.02, s.z());
    };
}

Builder Stool(const V3& s) {
    return [s](MeshBuilder& mb) {
        const double r = 0.5 * std::min(s.x(), s.y());
        mb.AddCylinder(0.0, 0.0, r, s.z() - 0.04, s.z(), 16);
        for (int k = 0; k < 4; ++k) {
            const double a = 0.25 * std::numbers::pi + 0.5 * std::numbers::pi * k;
            mb.AddCylinder(0.7 * r * std::cos(a), 0.7 * r * std::sin(a), 0.015, 0.0, s.z() - 0.04,
                           8);
        }
    };
}

/// An open box: bottom and four thin walls (a laundry basket, a crate).
Builder Basket(const V3& s) {
    return [s](MeshBuilder& mb) {
        const double w = 0.5 * s.x(), d = 0.5 * s.y(), t = 0.012;
        Box(mb, -w, -d, 0.0, w, d, t);
        Box(mb, -w, -d, t, w, -d + t, s.z());
        Box(mb, -w, d - t, t, w, d, s.z());
        Box(mb, -w, -d + t, t, -w + t, d - t, s.z());
        Box(mb, w - t, -d + t, t, w, d - t, s.z());
    };
}

/// A soft heap: flat slabs shrinking upwards, each shifted (clothes, a bag of laundry).
Builder Heap(const V3& s, core::Rng& rng) {
    const int n = rng.Int(2, 4);
    std::vector<std::array<double, 4>> layers;  // half w, half d, dx, dy
    for (int k = 0; k < n; ++k) {
        const double f = 1.0 - 0.6 * k / n;
        const double hw = 0.5 * s.x() * f * rng.Uniform(0.8, 1.0);
        const double hd = 0.5 * s.y() * f * rng.Uniform(0.8, 1.0);
        const double dx = (0.5 * s.x() - hw) * rng.Uniform(-1.0, 1.0);
        const double dy = (0.5 * s.y() - hd) * rng.Uniform(-1.0, 1.0);
        layers.push_back({hw, hd, dx, dy});
    }
    return [s, layers](MeshBuilder& mb) {
        const double t = s.z() / static_cast<double>(layers.size());
        for (size_t k = 0; k < layers.size(); ++k) {
            const auto& l = layers[k];
            Box(mb, l[2] - l[0], l[3] - l[1], t * k, l[2] + l[0], l[3] + l[1], t * (k + 1));
        }
    };
}

/// A chest of drawers (nightstand, dresser): carcass, drawer fronts and handles.
Builder Drawers(const V3& s, int drawers) {
    return [s, drawers](MeshBuilder& mb) {
        const double w = s.x(), d = s.y(), h = s.z(), front = 0.5 * d - 0.025;
        Box(mb, -0.5 * w, -0.5 * d, 0.0, 0.5 * w, front, h);
        for (int k = 0; k < drawers; ++k) {
            const double z0 = 0.06 + k * (h - 0.08) / drawers, z1 = z0 + (h - 0.08) / drawers;
            Box(mb, -0.5 * w + 0.01, front, z0 + 0.004, 0.5 * w - 0.01, front + 0.018, z1 - 0.004);
            Box(mb, -0.06, front + 0.018, 0.5 * (z0 + z1) - 0.01, 0.06, 0.5 * d,
                0.5 * (z0 + z1) + 0.01);
        }
    };
}

/// A board on the wall with a tray at its foot (whiteboard) or without (mirror, towel: flat).
Builder WallBoard(const V3& s, bool tray) {
    return [s, tray](MeshBuilder& mb) {
        const double back = -0.5 * s.y();
        Box(mb, -0.5 * s.x(), back, tray ? 0.04 : 0.0, 0.5 * s.x(), back + 0.02, s.z());
        if (tray) Box(mb, -0.5 * s.x(), back, 0.0, 0.5 * s.x(), 0.5 * s.y(), 0.04);
    };
}

// ---- what goes where ----

enum class Thing {
    kBookStack,
    kBox,
    kMonitor,
    kKeyboard,
    kLaptop,
    kLamp,
    kBottle,
    kCup,
    kPlant,
    kTelevision,
    kMicrowave,
    kKettle
};

struct ThingInfo {
    int label;
    const char* category;
    double w0, w1, d0, d1, h0, h1;
};

const ThingInfo& Info(Thing t) {
    static constexpr std::array<ThingInfo, 12> kInfo = {{
        {nyu40::kBooks, "book", 0.14, 0.30, 0.11, 0.24, 0.03, 0.18},
        {nyu40::kBox, "box", 0.12, 0.45, 0.12, 0.40, 0.08, 0.35},
        {nyu40::kOtherProp, "monitor", 0.45, 0.70, 0.20, 0.24, 0.34, 0.50},
        {nyu40::kOtherProp, "keyboard", 0.40, 0.46, 0.13, 0.16, 0.025, 0.035},
        {nyu40::kOtherProp, "laptop", 0.30, 0.38, 0.21, 0.26, 0.20, 0.25},
        {nyu40::kLamp, "lamp", 0.18, 0.36, 0.18, 0.36, 0.30, 0.60},
        {nyu40::kOtherProp, "bottle", 0.06, 0.09, 0.06, 0.09, 0.18, 0.32},
        {nyu40::kOtherProp, "cup", 0.07, 0.10, 0.07, 0.10, 0.08, 0.12},
        {nyu40::kOtherProp, "plant", 0.14, 0.35, 0.14, 0.35, 0.20, 0.55},
        {nyu40::kTelevision, "tv", 0.80, 1.40, 0.20, 0.28, 0.52, 0.90},
        {nyu40::kOtherProp, "microwave", 0.44, 0.52, 0.34, 0.40, 0.26, 0.31},
        {nyu40::kOtherProp, "kettle", 0.15, 0.20, 0.15, 0.20, 0.20, 0.26},
    }};
    return kInfo[static_cast<size_t>(t)];
}

V3 SampleSize(Thing t, core::Rng& rng) {
    const ThingInfo& i = Info(t);
    const double w = rng.Uniform(i.w0, i.w1);
    double d = rng.Uniform(i.d0, i.d1);
    double h = rng.Uniform(i.h0, i.h1);
    if (t == Thing::kLamp || t == Thing::kBottle || t == Thing::kCup || t == Thing::kPlant ||
        t == Thing::kKettle)
        d = w;
    if (t == Thing::kTelevision) h = 0.06 + 0.58 * w;
    return {w, d, h};
}

Builder Build(Thing t, const V3& s, core::Rng& rng) {
    switch (t) {
        case Thing::kBookStack:
            return BookStack(s, rng);
        case Thing::kMonitor:
            return Monitor(s);
        case Thing::kLaptop:
            return Laptop(s);
        case Thing::kLamp:
            return Lamp(s);
        case Thing::kBottle:
            return Bottle(s);
        case Thing::kCup:
        case Thing::kKettle:
            return Cylinder(s);
        case Thing::kPlant:
            return Plant(s, rng);
        case Thing::kTelevision:
            return Television(s);
        case Thing::kMicrowave:
            return Microwave(s);
        case Thing::kBox:
        case Thing::kKeyboard:
            break;
    }
    return Solid(s);
}

/// A horizontal surface things can stand on: an object's top.
struct Support {
    const RoomObject* object = nullptr;
    Eigen::Vector2d c{0, 0};
    double yaw = 0.0;
    Eigen::Vector2d half{0, 0};  ///< usable half extents
    double z = 0.0;              ///< world height of the surface
};

/// Puts `t` on `s` at a random place, facing the support's front with a little jitter; `at_x`,
/// `at_y` in [-1, 1] pin the offset to that share of the free range (anything above 1: drawn).
/// False when it does not fit in `tries`.
bool PutOn(Clutter& cl, const Support& s, Thing t, int tries = 12, double at_x = 2.0,
           double at_y = 2.0) {
    core::Rng& rng = cl.rng;
    const V3 size = SampleSize(t, rng);
    const bool facing = t == Thing::kMonitor || t == Thing::kTelevision || t == Thing::kLaptop ||
                        t == Thing::kKeyboard || t == Thing::kMicrowave;
    const double jitter = facing ? 0.15 : std::numbers::pi;
    for (int k = 0; k < tries; ++k) {
        const double yaw_off = rng.Uniform(-jitter, jitter);
        const double r = facing ? 0.0 : 0.5 * size.head<2>().norm();
        const double hx = facing ? 0.5 * size.x() + 0.02 : r,
                     hy = facing ? 0.5 * size.y() + 0.02 : r;
        const double ax = s.half.x() - hx, ay = s.half.y() - hy;
        if (ax < 0.0 || ay < 0.0) return false;
        const double u = rng.Uniform(-ax, ax);
        const double v = rng.Uniform(-ay, ay);
        const double lx = at_x <= 1.0 ? at_x * ax : u, ly = at_y <= 1.0 ? at_y * ay : v;
        Obb box;
        box.c = s.c + Rot(s.yaw, lx, ly);
        box.yaw = s.yaw + yaw_off;
        box.half = 0.5 * size.head<2>();
        box.z0 = s.z;
        box.z1 = s.z + size.z();
        if (!cl.Free(box, s.object->instance, true)) continue;
        const ThingInfo& info = Info(t);
        cl.Emit(info.label, info.category, box.c, box.yaw, s.z, size, Build(t, size, rng));
        return true;
    }
    return false;
}

/// The things a support of this kind tends to carry, with their weights.
std::vector<std::pair<Thing, double>> Mix(const RoomObject& o) {
    if (o.label == nyu40::kDesk)
        return {{Thing::kBookStack, 3}, {Thing::kCup, 2}, {Thing::kBottle, 1.5},
                {Thing::kLamp, 1.5},    {Thing::kBox, 1}, {Thing::kPlant, 0.7},
                {Thing::kLaptop, 0.7}};
    if (o.label == nyu40::kTable)
        return {{Thing::kCup, 3},     {Thing::kBottle, 2}, {Thing::kBookStack, 2},
                {Thing::kPlant, 1.5}, {Thing::kLaptop, 1}, {Thing::kBox, 1}};
    if (o.label == nyu40::kCounter)
        return {{Thing::kBottle, 3},
                {Thing::kKettle, 1.5},
                {Thing::kCup, 2},
                {Thing::kBox, 1.5},
                {Thing::kPlant, 1}};
    return {{Thing::kBookStack, 2},
            {Thing::kBox, 2},
            {Thing::kLamp, 1.5},
            {Thing::kPlant, 1.5},
            {Thing::kBottle, 1}};
}

Thing Draw(const std::vector<std::pair<Thing, double>>& mix, core::Rng& rng) {
    double total = 0.0;
    for (const auto& m : mix) total += m.second;
    double u = rng.Uniform(0.0, total);
    for (const auto& m : mix) {
        if (u < m.second) return m.first;
        u -= m.second;
    }
    return mix.back().first;
}

Support TopOf(const RoomObject& o, double margin) {
    Support s;
    s.object = &o;
    s.c = o.center.head<2>();
    s.yaw = o.yaw;
    s.half = (0.5 * o.size.head<2>()).array() - margin;
    if (o.category == "round table") s.half *= 0.7;
    s.z = o.center.z() + 0.5 * o.size.z();
    return s;
}

/// The tops clutter can stand on: tables, desks, counters, cabinets below eye level (not the
/// kitchen base units under a counter), tv stands, washing machines and generator 2's chests.
bool HasUsableTop(const RoomObject& o) {
    const double top = o.center.z() + 0.5 * o.size.z();
    if (o.label == nyu40::kTable || o.label == nyu40::kDesk || o.label == nyu40::kCounter)
        return true;
    if (o.label == nyu40::kCabinet)
        return o.category != "kitchen cabinet" && o.category != "bathroom vanity" && top < 1.4;
    return o.category == "tv stand" || o.category == "washing machine" ||
           o.label == nyu40::kNightStand || o.label == nyu40::kDresser ||
           o.label == nyu40::kShelves;
}

void FillTop(Clutter& cl, const Support& s) {
    core::Rng& rng = cl.rng;
    const RoomObject& o = *s.object;
    if (o.category == "tv stand" && rng.Chance(0.85)) PutOn(cl, s, Thing::kTelevision, 6, 0.0);
    if (o.label == nyu40::kDesk) {
        if (rng.Chance(0.6)) {
            if (PutOn(cl, s, Thing::kMonitor, 8, rng.Uniform(-0.6, 0.6), -1.0) && rng.Chance(0.8))
                PutOn(cl, s, Thing::kKeyboard, 8, rng.Uniform(-0.4, 0.4), 0.6);
        } else if (rng.Chance(0.5)) {
            PutOn(cl, s, Thing::kLaptop, 8);
        }
    }
    if (o.label == nyu40::kCounter && rng.Chance(0.5))
        PutOn(cl, s, Thing::kMicrowave, 8, 2.0, -1.0);
    const double area = 4.0 * s.half.x() * s.half.y();
    const int n = rng.Int(0, std::max(1, static_cast<int>(std::ceil(area / 0.18))));
    const auto mix = Mix(o);
    for (int k = 0; k < n; ++k) PutOn(cl, s, Draw(mix, rng));
}

/// Books (now and then a box) on the inner boards of bookshelves and tv stands.
void FillShelves(Clutter& cl, const RoomObject& o, const std::vector<double>& levels) {
    core::Rng& rng = cl.rng;
    const double t = 0.018, inner_w = o.size.x() - 2 * t - 0.004, inner_d = o.size.y() - 0.03;
    const double base = o.center.z() - 0.5 * o.size.z();
    for (size_t k = 0; k < levels.size(); ++k) {
        const double top = k + 1 < levels.size() ? levels[k + 1] - t : o.size.z() - t;
        const double clear = top - levels[k] - 0.01;
        if (clear < 0.08 || rng.Chance(0.15)) continue;
        // A tv stand's shelf has a divider at x = 0: one side only.
        const bool divided = o.category == "tv stand";
        const double span = divided ? 0.5 * inner_w - t : inner_w;
        const double fill = rng.Uniform(0.3, 1.0);
        const double w = span * fill;
        const double left = divided && rng.Chance(0.5) ? 0.5 * inner_w - span : -0.5 * inner_w;
        const double x0 = left + (span - w) * rng.Unit();
        const double row_h = rng.Uniform(0.16, 0.3);  // z before y: see DrawSize
        const double row_d = rng.Uniform(0.14, 0.26);
        const V3 size(w, std::min(inner_d, row_d), std::min(clear, row_h));
        const Eigen::Vector2d c =
            o.center.head<2>() +
            Rot(o.yaw, x0 + 0.5 * w, -0.5 * o.size.y() + 0.01 + 0.5 * size.y());
        if (o.category == "tv stand" || rng.Chance(0.2)) {
            const double box_h = rng.Uniform(0.08, 0.25);  // z before x: see DrawSize
            const double box_w = rng.Uniform(0.15, 0.4);
            const V3 b(std::min(w, box_w), size.y(), std::min(clear, box_h));
            cl.Emit(nyu40::kBox, "box", c, o.yaw, base + levels[k], b, Solid(b));
            continue;
        }
        cl.Emit(nyu40::kBooks, "book", c, o.yaw, base + levels[k], size, BookRow(size, rng));
    }
}

/// A piece of small furniture against a wall, or beside `next_to` (its back aligned with it).
bool AddPiece(Clutter& cl, int label, const char* category, const V3& size, const Builder& build,
              const RoomObject* next_to = nullptr, double z0 = 0.0, double gap = 0.01) {
    auto box_at = [&](const Eigen::Vector2d& c, double yaw) {
        Obb box;
        box.c = c;
        box.yaw = yaw;
        box.half = 0.5 * size.head<2>();
        box.z0 = z0;
        box.z1 = z0 + size.z();
        return box;
    };
    if (next_to) {
        for (const double side : {1.0, -1.0}) {
            const double x = side * (0.5 * next_to->size.x() + 0.03 + 0.5 * size.x());
            const double y = -0.5 * next_to->size.y() + 0.5 * size.y();
            const Obb box =
                box_at(next_to->center.head<2>() + Rot(next_to->yaw, x, y), next_to->yaw);
            if (!cl.Free(box, -1, true)) continue;
            cl.ctx.layout.Occupy(box);
            cl.Emit(label, category, box.c, box.yaw, z0, size, build);
            return true;
        }
        return false;
    }
    for (int t = 0; t < 20; ++t) {
        const auto pose =
            cl.ctx.layout.PlaceAgainstWall(cl.rng, size.x(), size.y(), z0, size.z(), gap, 0.03, 3);
        if (!pose) continue;
        const Obb box = box_at(pose->c, pose->yaw);
        // PlaceAgainstWall has occupied the box; when it clashes with clutter it stays occupied,
        // a little space no later thing takes (deterministic, and the rooms are pinned).
        if (!cl.Free(box, -1, false)) continue;
        cl.Emit(label, category, box.c, box.yaw, z0, size, build);
        return true;
    }
    return false;
}

const RoomObject* Find(const Room& room, int label, const char* category = nullptr) {
    for (const RoomObject& o : room.objects) {
        if (o.label == label && (!category || o.category == category)) return &o;
    }
    return nullptr;
}

/// Small furniture and wall things by room type; each may become a support.
void AddPieces(Clutter& cl) {
    RoomContext& ctx = cl.ctx;
    core::Rng& rng = cl.rng;
    const RoomType type = ctx.room.type;
    if (type == RoomType::kBedroom) {
        if (const RoomObject* bed = Find(ctx.room, nyu40::kBed); bed && rng.Chance(0.8)) {
            const RoomObject bed_copy = *bed;  // objects grows below
            const int n = rng.Int(1, 2);
            for (int k = 0; k < n; ++k) {
                const V3 s = DrawSize(rng, 0.4, 0.55, 0.35, 0.45, 0.45, 0.65);
                AddPiece(cl, nyu40::kNightStand, "nightstand", s, Drawers(s, rng.Int(1, 2)),
                         &bed_copy);
            }
        }
        if (rng.Chance(0.5)) {
            const V3 s = DrawSize(rng, 0.8, 1.3, 0.42, 0.52, 0.75, 1.05);
            AddPiece(cl, nyu40::kDresser, "dresser", s, Drawers(s, rng.Int(3, 4)));
        }
    }
    if (type == RoomType::kOffice || type == RoomType::kBedroom) {
        std::vector<RoomObject> desks;
        for (const RoomObject& o : ctx.room.objects)
            if (o.label == nyu40::kDesk) desks.push_back(o);
        for (const RoomObject& d : desks) {
            if (!rng.Chance(0.5)) continue;
            const V3 s = DrawSize(rng, 0.17, 0.22, 0.4, 0.48, 0.36, 0.46);
            AddPiece(cl, nyu40::kOtherProp, "computer tower", s, Solid(s), &d);
        }
    }
    if (type == RoomType::kOffice && rng.Chance(0.6)) {
        const V3 s = DrawXZ(rng, 1.2, 2.4, 0.06, 0.9, 1.2);
        AddPiece(cl, nyu40::kWhiteboard, "whiteboard", s, WallBoard(s, true), nullptr,
                 rng.Uniform(0.8, 0.95), 0.005);
    }
    if (type == RoomType::kBathroom) {
        if (rng.Chance(0.8)) {
            const V3 s = DrawXZ(rng, 0.45, 0.9, 0.02, 0.5, 0.8);
            AddPiece(cl, nyu40::kMirror, "mirror", s, WallBoard(s, false), nullptr,
                     rng.Uniform(1.1, 1.25), 0.005);
        }
        const int towels = rng.Int(0, 2);
        for (int k = 0; k < towels; ++k) {
            const V3 s = DrawXZ(rng, 0.3, 0.6, 0.03, 0.4, 0.8);
            AddPiece(cl, nyu40::kTowel, "towel", s, WallBoard(s, false), nullptr,
                     rng.Uniform(0.7, 1.0), 0.01);
        }
    }
    if (type != RoomType::kBathroom && rng.Chance(0.3)) {
        const double d = rng.Uniform(0.2, 0.28);  // y before x: see DrawSize
        const V3 s(rng.Uniform(0.6, 1.2), d, 0.025);
        AddPiece(cl, nyu40::kShelves, "shelf", s, Solid(s), nullptr, rng.Uniform(1.2, 1.6), 0.005);
    }
    if ((type == RoomType::kLivingRoom || type == RoomType::kOffice) && rng.Chance(0.5)) {
        const V3 s = DrawXZ(rng, 0.3, 0.5, 0.0, 0.6, 1.3);
        const V3 size(s.x(), s.x(), s.z());
        AddPiece(cl, nyu40::kOtherProp, "plant", size, Plant(size, rng));
    }
    if ((type == RoomType::kKitchen || type == RoomType::kOffice) && rng.Chance(0.3)) {
        const double r = rng.Uniform(0.3, 0.38);
        const V3 s(r, r, rng.Uniform(0.45, 0.75));
        AddPiece(cl, nyu40::kOtherProp, "stool", s, Stool(s));
    }
}

/// Things on the floor, mostly against walls.
void AddFloorThings(Clutter& cl) {
    RoomContext& ctx = cl.ctx;
    core::Rng& rng = cl.rng;
    double area = 0.0;
    const auto& ol = ctx.room.outline;
    for (size_t i = 0; i < ol.size(); ++i)
        area += ol[i].x() * ol[(i + 1) % ol.size()].y() - ol[(i + 1) % ol.size()].x() * ol[i].y();
    area *= 0.5;
    const int n = rng.Int(1, 2 + static_cast<int>(area / 8.0));
    struct FloorThing {
        int label;
        const char* category;
        double x0, x1, y0, y1, z0, z1;
        Builder (*build)(const V3&, core::Rng&);
    };
    static constexpr std::array<FloorThing, 7> kThings = {{
        {nyu40::kBox, "box", 0.25, 0.6, 0.2, 0.5, 0.15, 0.5,
         [](const V3& s, core::Rng&) { return Solid(s); }},
        {nyu40::kOtherProp, "backpack", 0.28, 0.36, 0.18, 0.26, 0.38, 0.5,
         [](const V3& s, core::Rng&) { return Backpack(s); }},
        {nyu40::kOtherProp, "shoe", 0.22, 0.26, 0.26, 0.31, 0.09, 0.13,
         [](const V3& s, core::Rng&) { return Shoes(s); }},
        {nyu40::kOtherProp, "suitcase", 0.4, 0.5, 0.22, 0.3, 0.6, 0.8,
         [](const V3& s, core::Rng&) { return Suitcase(s); }},
        {nyu40::kOtherProp, "laundry basket", 0.35, 0.5, 0.3, 0.4, 0.35, 0.55,
         [](const V3& s, core::Rng&) { return Basket(s); }},
        {nyu40::kClothes, "clothes", 0.3, 0.6, 0.3, 0.5, 0.08, 0.2, Heap},
        {nyu40::kBag, "bag", 0.3, 0.45, 0.25, 0.4, 0.25, 0.45, Heap},
    }};
    for (int k = 0; k < n; ++k) {
        const FloorThing& t = kThings[static_cast<size_t>(rng.Int(0, 6))];
        const V3 s = DrawSize(rng, t.x0, t.x1, t.y0, t.y1, t.z0, t.z1);
        const Builder b = t.build(s, rng);
        AddPiece(cl, t.label, t.category, s, b, nullptr, 0.0, rng.Uniform(0.01, 0.08));
    }
}

}  // namespace

void AddClutter(RoomContext& ctx, core::Rng& rng) {
    Clutter cl{ctx, rng, {}};
    AddPieces(cl);
    // Supports are read from a copy: Emit appends to room.objects.
    const std::vector<RoomObject> objects = ctx.room.objects;
    for (const RoomObject& o : objects) {
        if (!HasUsableTop(o) || rng.Chance(0.15)) continue;
        FillTop(cl, TopOf(o, 0.02));
    }
    for (const ShelfLevels& sl : ctx.shelves) {
        for (const RoomObject& o : objects) {
            if (o.instance == sl.instance) FillShelves(cl, o, sl.z);
        }
    }
    AddFloorThings(cl);
}

}  // namespace utto::synth::detail

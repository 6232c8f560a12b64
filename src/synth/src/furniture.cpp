#include "furniture.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "utto/synth/labels.hpp"

namespace utto::synth::detail {
namespace {

using V3 = Eigen::Vector3d;

// Sizes: catalogue and IKEA-style ranges (w across, d front-back, h up), metres.
constexpr std::array<KindInfo, 30> kCatalogue = {{
    {nyu40::kChair, "chair", 0.42, 0.50, 0.46, 0.55, 0.80, 0.95},
    {nyu40::kChair, "office chair", 0.60, 0.66, 0.60, 0.66, 0.90, 1.10},
    {nyu40::kChair, "armchair", 0.75, 0.90, 0.78, 0.90, 0.78, 0.95},
    {nyu40::kTable, "dining table", 1.20, 1.80, 0.75, 0.95, 0.72, 0.76},
    {nyu40::kTable, "round table", 0.80, 1.10, 0.80, 1.10, 0.72, 0.76},
    {nyu40::kTable, "coffee table", 0.90, 1.30, 0.50, 0.70, 0.38, 0.46},
    {nyu40::kDesk, "desk", 1.10, 1.60, 0.60, 0.80, 0.72, 0.76},
    {nyu40::kBed, "bed", 0.90, 1.80, 2.00, 2.10, 0.90, 1.15},
    {nyu40::kSofa, "sofa", 1.60, 2.30, 0.85, 0.95, 0.78, 0.90},
    {nyu40::kCabinet, "cabinet", 0.60, 1.00, 0.40, 0.50, 0.70, 1.00},
    {nyu40::kCabinet, "file cabinet", 0.40, 0.50, 0.55, 0.65, 0.70, 1.30},
    {nyu40::kCabinet, "kitchen cabinet", 0.40, 0.80, 0.58, 0.58, 0.86, 0.86},
    {nyu40::kCabinet, "kitchen cabinet", 0.40, 0.80, 0.33, 0.35, 0.65, 0.72},
    {nyu40::kCabinet, "bathroom vanity", 0.60, 1.00, 0.45, 0.55, 0.78, 0.82},
    {nyu40::kBookshelf, "bookshelf", 0.60, 1.00, 0.28, 0.38, 1.00, 2.00},
    {nyu40::kPicture, "picture", 0.35, 1.10, 0.03, 0.03, 0.30, 0.80},
    {nyu40::kCounter, "kitchen counter", 1.20, 3.00, 0.62, 0.62, 0.04, 0.04},
    {nyu40::kSink, "sink", 0.50, 0.70, 0.40, 0.45, 0.30, 0.30},
    {nyu40::kSink, "sink", 0.50, 0.60, 0.42, 0.50, 0.85, 0.90},
    {nyu40::kRefrigerator, "refrigerator", 0.60, 0.80, 0.65, 0.75, 1.70, 1.90},
    {nyu40::kToilet, "toilet", 0.38, 0.42, 0.65, 0.72, 0.75, 0.82},
    {nyu40::kBathtub, "bathtub", 1.50, 1.70, 0.70, 0.80, 0.50, 0.60},
    {nyu40::kShowerCurtain, "shower curtain", 1.50, 1.70, 0.08, 0.08, 1.30, 1.40},
    {nyu40::kCurtain, "curtain", 0.30, 0.50, 0.10, 0.12, 1.20, 2.40},
    {nyu40::kOtherFurniture, "wardrobe", 0.90, 1.50, 0.55, 0.62, 1.90, 2.20},
    {nyu40::kOtherFurniture, "tv stand", 1.00, 1.60, 0.38, 0.48, 0.45, 0.60},
    {nyu40::kOtherFurniture, "ottoman", 0.45, 0.80, 0.45, 0.60, 0.38, 0.45},
    {nyu40::kOtherFurniture, "trash can", 0.25, 0.35, 0.25, 0.35, 0.30, 0.60},
    {nyu40::kOtherFurniture, "washing machine", 0.60, 0.60, 0.60, 0.60, 0.85, 0.85},
    {nyu40::kOtherFurniture, "radiator", 0.60, 1.20, 0.10, 0.10, 0.50, 0.65},
}};

// Thin helpers in the local frame of one object.
struct Draw {
    MeshBuilder& mb;
    void Box(double x0, double y0, double z0, double x1, double y1, double z1) const {
        mb.AddBox(V3(x0, y0, z0), V3(x1, y1, z1), z0 > 1e-6);
    }
    void Cyl(double x, double y, double r, double z0, double z1, int seg = 16) const {
        mb.AddCylinder(x, y, r, z0, z1, seg);
    }
};

void Legs(const Draw& d, double w, double dp, double z1, double inset, double t, bool round) {
    for (int i = 0; i < 4; ++i) {
        const double x = (i & 1) ? 0.5 * w - inset - 0.5 * t : -0.5 * w + inset + 0.5 * t;
        const double y = (i & 2) ? 0.5 * dp - inset - 0.5 * t : -0.5 * dp + inset + 0.5 * t;
        if (round)
            d.Cyl(x, y, 0.5 * t, 0.0, z1, 10);
        else
            d.Box(x - 0.5 * t, y - 0.5 * t, 0.0, x + 0.5 * t, y + 0.5 * t, z1);
    }
}

void Chair(const Draw& d, double w, double dp, double h, core::Rng& rng) {
    const double sh = rng.Uniform(0.44, 0.48), t = rng.Uniform(0.03, 0.045);
    Legs(d, w, dp, sh - 0.04, 0.01, t, rng.Chance(0.4));
    d.Box(-0.5 * w, -0.5 * dp, sh - 0.04, 0.5 * w, 0.5 * dp, sh);
    const double y0 = -0.5 * dp, y1 = y0 + 0.035;
    d.Box(-0.5 * w, y0, sh, -0.5 * w + 0.035, y1, h);  // back posts
    d.Box(0.5 * w - 0.035, y0, sh, 0.5 * w, y1, h);
    if (rng.Chance(0.5)) {
        d.Box(-0.5 * w + 0.035, y0, sh + 0.15, 0.5 * w - 0.035, y1, h);  // solid back
    } else {
        const int slats = rng.Int(2, 4);
        for (int k = 0; k < slats; ++k) {
            const double z = h - 0.02 - k * (h - sh - 0.12) / slats;
            d.Box(-0.5 * w + 0.035, y0 + 0.005, z - 0.05, 0.5 * w - 0.035, y1 - 0.005, z);
        }
    }
}

void OfficeChair(const Draw& d, double w, double dp, double h, core::Rng& rng, MeshBuilder& mb) {
    const Eigen::Isometry3d base = mb.frame();
    const double arm = 0.5 * std::min(w, dp) - 0.02;
    for (int k = 0; k < 5; ++k) {
        const double a = 2.0 * std::numbers::pi * k / 5.0 + std::numbers::pi / 2.0;
        mb.SetFrame(base * Eigen::AngleAxisd(a, V3::UnitZ()));
        d.Box(0.0, -0.02, 0.04, arm, 0.02, 0.08);
        d.Cyl(arm - 0.02, 0.0, 0.02, 0.0, 0.04, 8);  // caster
    }
    mb.SetFrame(base);
    d.Cyl(0.0, 0.0, 0.03, 0.08, 0.44, 10);
    const double sh = rng.Uniform(0.46, 0.52);
    d.Box(-0.5 * w + 0.03, -0.5 * dp + 0.08, 0.44, 0.5 * w - 0.03, 0.5 * dp - 0.02, sh);
    d.Box(-0.03, -0.5 * dp + 0.02, 0.44, 0.03, -0.5 * dp + 0.06, 0.62);
    d.Box(-0.5 * w + 0.06, -0.5 * dp, 0.6, 0.5 * w - 0.06, -0.5 * dp + 0.07, h);
    if (rng.Chance(0.6)) {
        for (double s : {-1.0, 1.0}) {
            const double x = s * (0.5 * w - 0.03);
            d.Box(x - 0.025, -0.1, sh, x + 0.025, -0.06, sh + 0.2);
            d.Box(x - 0.03, -0.2, sh + 0.2, x + 0.03, 0.12, sh + 0.23);
        }
    }
}

void Sofa(const Draw& d, double w, double dp, double h, int seats, core::Rng& rng) {
    const double aw = rng.Uniform(0.12, 0.22), legs = rng.Uniform(0.06, 0.12), seat = legs + 0.3;
    Legs(d, w, dp, legs, 0.04, 0.05, true);
    d.Box(-0.5 * w, -0.5 * dp, legs, 0.5 * w, 0.5 * dp, seat);
    const double arm_h = seat + rng.Uniform(0.18, 0.26);
    d.Box(-0.5 * w, -0.5 * dp, seat, -0.5 * w + aw, 0.5 * dp, arm_h);
    d.Box(0.5 * w - aw, -0.5 * dp, seat, 0.5 * w, 0.5 * dp, arm_h);
    d.Box(-0.5 * w + aw, -0.5 * dp, seat, 0.5 * w - aw, -0.5 * dp + 0.18, h);
    const double inner = w - 2 * aw, cw = inner / seats;
    for (int k = 0; k < seats; ++k) {
        const double x0 = -0.5 * w + aw + k * cw;
        d.Box(x0 + 0.005, -0.5 * dp + 0.18, seat, x0 + cw - 0.005, 0.5 * dp - 0.01, seat + 0.11);
        if (rng.Chance(0.7))
            d.Box(x0 + 0.01, -0.5 * dp + 0.18, seat + 0.11, x0 + cw - 0.01, -0.5 * dp + 0.32,
                  h - 0.06);
    }
}

void Table(const Draw& d, double w, double dp, double h, core::Rng& rng, bool coffee) {
    const double top = rng.Uniform(0.025, 0.05), leg = rng.Uniform(0.04, 0.07),
                 inset = rng.Uniform(0.02, 0.08);
    d.Box(-0.5 * w, -0.5 * dp, h - top, 0.5 * w, 0.5 * dp, h);
    Legs(d, w, dp, h - top, inset, leg, rng.Chance(0.4));
    if (coffee && rng.Chance(0.6))
        d.Box(-0.5 * w + inset + leg, -0.5 * dp + inset, 0.1, 0.5 * w - inset - leg,
              0.5 * dp - inset, 0.12);
    if (!coffee && rng.Chance(0.5)) {
        const double x0 = -0.5 * w + inset + leg, x1 = 0.5 * w - inset - leg;
        d.Box(x0, -0.5 * dp + inset, h - top - 0.08, x1, -0.5 * dp + inset + 0.02, h - top);
        d.Box(x0, 0.5 * dp - inset - 0.02, h - top - 0.08, x1, 0.5 * dp - inset, h - top);
    }
}

void Desk(const Draw& d, double w, double dp, double h, core::Rng& rng) {
    const double top = 0.03;
    d.Box(-0.5 * w, -0.5 * dp, h - top, 0.5 * w, 0.5 * dp, h);
    if (rng.Chance(0.5)) {
        const double px = -0.5 * w + 0.42;
        d.Box(-0.5 * w, -0.5 * dp, 0.0, px, 0.5 * dp - 0.02, h - top);  // drawer pedestal
        for (int k = 0; k < 3; ++k) {
            const double z0 = 0.02 + k * (h - top - 0.02) / 3.0,
                         z1 = z0 + (h - top - 0.02) / 3.0 - 0.01;
            d.Box(-0.5 * w + 0.01, 0.5 * dp - 0.02, z0, px - 0.01, 0.5 * dp - 0.005, z1);
            d.Box(-0.5 * w + 0.15, 0.5 * dp - 0.005, z1 - 0.05, px - 0.15, 0.5 * dp, z1 - 0.035);
        }
        d.Box(0.5 * w - 0.03, -0.5 * dp, 0.0, 0.5 * w, 0.5 * dp, h - top);
    } else {
        Legs(d, w, dp, h - top, 0.03, 0.05, rng.Chance(0.5));
    }
    d.Box(-0.5 * w + 0.05, -0.5 * dp + 0.03, 0.3, 0.5 * w - 0.05, -0.5 * dp + 0.05,
          h - top);  // modesty panel
}

void Bed(const Draw& d, double w, double dp, double h, core::Rng& rng) {
    const double head = 0.06, base = rng.Uniform(0.3, 0.4), mat = base + rng.Uniform(0.18, 0.26);
    const bool foot = rng.Chance(0.4);
    const double y1 = 0.5 * dp - (foot ? 0.05 : 0.0);
    Legs(d, w, dp - head, 0.1, 0.02, 0.06, false);
    d.Box(-0.5 * w, -0.5 * dp + head, 0.1, 0.5 * w, y1, base);
    d.Box(-0.5 * w + 0.02, -0.5 * dp + head, base, 0.5 * w - 0.02, y1 - 0.02, mat);
    d.Box(-0.5 * w, -0.5 * dp, 0.0, 0.5 * w, -0.5 * dp + head, h);
    if (foot) d.Box(-0.5 * w, y1, 0.0, 0.5 * w, 0.5 * dp, base + 0.2);
    const int pillows = w > 1.2 ? 2 : 1;
    const double pw = std::min(0.6, (w - 0.1) / pillows - 0.04);
    for (int k = 0; k < pillows; ++k) {
        const double cx = -0.5 * w + (k + 0.5) * w / pillows;
        d.Box(cx - 0.5 * pw, -0.5 * dp + head + 0.04, mat, cx + 0.5 * pw, -0.5 * dp + head + 0.4,
              mat + 0.12);
    }
    d.Box(-0.5 * w + 0.02, -0.5 * dp + head + 0.6, mat, 0.5 * w - 0.02, y1 - 0.03,
          mat + 0.04);  // duvet
}

void Cabinet(const Draw& d, double w, double dp, double h, int doors, bool drawers, bool plinth) {
    const double z0 = plinth ? 0.08 : 0.0, front = 0.5 * dp - 0.03;
    if (plinth) d.Box(-0.5 * w + 0.02, -0.5 * dp, 0.0, 0.5 * w - 0.02, front - 0.05, z0);
    d.Box(-0.5 * w, -0.5 * dp, z0, 0.5 * w, front, h);
    for (int k = 0; k < doors; ++k) {
        if (drawers) {
            const double zz0 = z0 + k * (h - z0) / doors + 0.004,
                         zz1 = z0 + (k + 1) * (h - z0) / doors - 0.004;
            d.Box(-0.5 * w + 0.004, front, zz0, 0.5 * w - 0.004, front + 0.02, zz1);
            d.Box(-0.08, front + 0.02, zz1 - 0.06, 0.08, 0.5 * dp, zz1 - 0.04);
        } else {
            const double x0 = -0.5 * w + k * w / doors + 0.004,
                         x1 = -0.5 * w + (k + 1) * w / doors - 0.004;
            d.Box(x0, front, z0 + 0.004, x1, front + 0.02, h - 0.004);
            const double hx = (k % 2 == 0) ? x1 - 0.04 : x0 + 0.02;
            const double hz = h > 1.2 ? z0 + 0.5 * (h - z0) : h - 0.15;
            d.Box(hx, front + 0.02, hz - 0.08, hx + 0.02, 0.5 * dp, hz + 0.08);
        }
    }
}

void Bookshelf(const Draw& d, double w, double dp, double h, core::Rng& rng,
               std::vector<double>* levels) {
    const double t = 0.018;
    d.Box(-0.5 * w, -0.5 * dp, 0.0, -0.5 * w + t, 0.5 * dp, h);
    d.Box(0.5 * w - t, -0.5 * dp, 0.0, 0.5 * w, 0.5 * dp, h);
    d.Box(-0.5 * w + t, -0.5 * dp, 0.0, 0.5 * w - t, 0.5 * dp, 0.06);
    d.Box(-0.5 * w + t, -0.5 * dp, h - t, 0.5 * w - t, 0.5 * dp, h);
    d.Box(-0.5 * w + t, -0.5 * dp, 0.06, 0.5 * w - t, -0.5 * dp + 0.01, h - t);
    const int shelves = std::max(1, static_cast<int>(h / rng.Uniform(0.3, 0.4)) - 1);
    if (levels) levels->push_back(0.06);
    for (int k = 1; k <= shelves; ++k) {
        const double z = 0.06 + k * (h - 0.06 - t) / (shelves + 1);
        d.Box(-0.5 * w + t, -0.5 * dp + 0.01, z - t, 0.5 * w - t, 0.5 * dp - 0.01, z);
        if (levels) levels->push_back(z);
    }
}

void Picture(const Draw& d, double w, double dp, double h) {
    const double f = 0.04;
    d.Box(-0.5 * w, -0.5 * dp, 0.0, 0.5 * w, 0.5 * dp, f);
    d.Box(-0.5 * w, -0.5 * dp, h - f, 0.5 * w, 0.5 * dp, h);
    d.Box(-0.5 * w, -0.5 * dp, f, -0.5 * w + f, 0.5 * dp, h - f);
    d.Box(0.5 * w - f, -0.5 * dp, f, 0.5 * w, 0.5 * dp, h - f);
    d.Box(-0.5 * w + f, -0.5 * dp, f, 0.5 * w - f, -0.5 * dp + 0.012, h - f);
}

void OpenBasin(const Draw& d, double w, double dp, double z0, double z1) {
    const double t = 0.02;
    d.Box(-0.5 * w, -0.5 * dp, z0, 0.5 * w, 0.5 * dp, z0 + t);
    d.Box(-0.5 * w, -0.5 * dp, z0 + t, 0.5 * w, -0.5 * dp + t, z1);
    d.Box(-0.5 * w, 0.5 * dp - t, z0 + t, 0.5 * w, 0.5 * dp, z1);
    d.Box(-0.5 * w, -0.5 * dp + t, z0 + t, -0.5 * w + t, 0.5 * dp - t, z1);
    d.Box(0.5 * w - t, -0.5 * dp + t, z0 + t, 0.5 * w, 0.5 * dp - t, z1);
}

void Toilet(const Draw& d, double w, double dp, double h) {
    const double r = 0.5 * w - 0.01, by = 0.5 * dp - r - 0.005;
    d.Box(-0.5 * w, -0.5 * dp, 0.40, 0.5 * w, -0.5 * dp + 0.18, h);
    d.Box(-0.11, -0.5 * dp + 0.12, 0.0, 0.11, by, 0.32);
    d.Cyl(0.0, by, r * 0.75, 0.0, 0.2, 16);
    d.Cyl(0.0, by, r, 0.2, 0.40, 20);
    d.Cyl(0.0, by, r, 0.40, 0.43, 20);
}

void Bathtub(const Draw& d, double w, double dp, double h) {
    const double t = 0.07;
    d.Box(-0.5 * w, -0.5 * dp, 0.0, 0.5 * w, -0.5 * dp + t, h);
    d.Box(-0.5 * w, 0.5 * dp - t, 0.0, 0.5 * w, 0.5 * dp, h);
    d.Box(-0.5 * w, -0.5 * dp + t, 0.0, -0.5 * w + t, 0.5 * dp - t, h);
    d.Box(0.5 * w - t, -0.5 * dp + t, 0.0, 0.5 * w, 0.5 * dp - t, h);
    d.Box(-0.5 * w + t, -0.5 * dp + t, 0.0, 0.5 * w - t, 0.5 * dp - t, 0.12);
}

void Refrigerator(const Draw& d, double w, double dp, double h, core::Rng& rng) {
    const double front = 0.5 * dp - 0.05, split = h * rng.Uniform(0.6, 0.72);
    d.Box(-0.5 * w, -0.5 * dp, 0.0, 0.5 * w, front, h);
    d.Box(-0.5 * w + 0.005, front, 0.02, 0.5 * w - 0.005, front + 0.03, split - 0.005);
    d.Box(-0.5 * w + 0.005, front, split + 0.005, 0.5 * w - 0.005, front + 0.03, h - 0.005);
    const double hx = 0.5 * w - 0.06;
    d.Box(hx, front + 0.03, split - 0.5, hx + 0.025, 0.5 * dp, split - 0.1);
    d.Box(hx, front + 0.03, split + 0.08, hx + 0.025, 0.5 * dp, split + 0.3);
}

void TvStand(const Draw& d, double w, double dp, double h, std::vector<double>* levels) {
    const double t = 0.02;
    d.Box(-0.5 * w, -0.5 * dp, h - t, 0.5 * w, 0.5 * dp, h);
    d.Box(-0.5 * w, -0.5 * dp, 0.0, 0.5 * w, 0.5 * dp, 0.05);
    d.Box(-0.5 * w, -0.5 * dp, 0.05, -0.5 * w + t, 0.5 * dp, h - t);
    d.Box(0.5 * w - t, -0.5 * dp, 0.05, 0.5 * w, 0.5 * dp, h - t);
    d.Box(-t * 0.5, -0.5 * dp, 0.05, t * 0.5, 0.5 * dp, h - t);
    d.Box(-0.5 * w + t, -0.5 * dp, 0.05, 0.5 * w - t, -0.5 * dp + 0.01, h - t);
    d.Box(-0.5 * w + t, -0.5 * dp + 0.01, 0.5 * h - t * 0.5, 0.5 * w - t, 0.5 * dp,
          0.5 * h + t * 0.5);
    if (levels) levels->push_back(0.5 * h + t * 0.5);
}

void Radiator(const Draw& d, double w, double dp, double h) {
    const int fins = std::max(3, static_cast<int>(w / 0.05));
    for (int k = 0; k < fins; ++k) {
        const double x = -0.5 * w + (k + 0.5) * w / fins;
        d.Box(x - 0.012, -0.5 * dp + 0.02, 0.0, x + 0.012, 0.5 * dp, h);
    }
    d.Box(-0.5 * w, -0.5 * dp, h - 0.04, 0.5 * w, -0.5 * dp + 0.02, h);
}

}  // namespace

const KindInfo& Info(Kind kind) { return kCatalogue[static_cast<size_t>(kind)]; }

Eigen::Vector3d SampleSize(Kind kind, core::Rng& rng) {
    const KindInfo& k = Info(kind);
    // Height, depth, width: the generator's draw order (see RoomContext::rng).
    const double height = rng.Uniform(k.h0, k.h1);
    const double depth = rng.Uniform(k.d0, k.d1);
    const double width = rng.Uniform(k.w0, k.w1);
    Eigen::Vector3d s(width, depth, height);
    if (kind == Kind::kRoundTable || kind == Kind::kTrashCan) s.y() = s.x();
    if (kind == Kind::kBed)
        s.x() =
            std::array<double, 4>{0.9, 1.4, 1.6, 1.8}[static_cast<size_t>(rng.Int(0, 3))] + 0.04;
    return s;
}

void BuildFurniture(Kind kind, const Eigen::Vector3d& size, core::Rng& rng, MeshBuilder& mb,
                    std::vector<double>* shelves) {
    const Draw d{mb};
    const double w = size.x(), dp = size.y(), h = size.z();
    switch (kind) {
        case Kind::kChair:
            Chair(d, w, dp, h, rng);
            break;
        case Kind::kOfficeChair:
            OfficeChair(d, w, dp, h, rng, mb);
            break;
        case Kind::kArmchair:
            Sofa(d, w, dp, h, 1, rng);
            break;
        case Kind::kSofa:
            Sofa(d, w, dp, h, w > 1.9 ? 3 : 2, rng);
            break;
        case Kind::kTable:
            Table(d, w, dp, h, rng, false);
            break;
        case Kind::kCoffeeTable:
            Table(d, w, dp, h, rng, true);
            break;
        case Kind::kRoundTable:
            d.Cyl(0, 0, 0.5 * w, h - 0.04, h, 32);
            d.Cyl(0, 0, 0.05, 0.03, h - 0.04, 12);
            d.Cyl(0, 0, std::min(0.3, 0.5 * w - 0.05), 0.0, 0.03, 24);
            break;
        case Kind::kDesk:
            Desk(d, w, dp, h, rng);
            break;
        case Kind::kBed:
            Bed(d, w, dp, h, rng);
            break;
        case Kind::kCabinet: {
            const bool drawers = rng.Chance(0.5);  // before the doors: see RoomContext::rng
            const int doors = rng.Int(1, 3);
            Cabinet(d, w, dp, h, doors, drawers, true);
            break;
        }
        case Kind::kFileCabinet:
            Cabinet(d, w, dp, h, h > 1.0 ? 4 : 3, true, false);
            break;
        case Kind::kKitchenCabinet:
            Cabinet(d, w, dp, h, w > 0.6 ? 2 : 1, rng.Chance(0.3), true);
            break;
        case Kind::kWallCabinet:
            Cabinet(d, w, dp, h, w > 0.6 ? 2 : 1, false, false);
            break;
        case Kind::kVanity:
            Cabinet(d, w, dp, h, 2, false, true);
            break;
        case Kind::kWardrobe:
            Cabinet(d, w, dp, h, w > 1.2 ? 3 : 2, false, rng.Chance(0.5));
            break;
        case Kind::kBookshelf:
            Bookshelf(d, w, dp, h, rng, shelves);
            break;
        case Kind::kPicture:
            Picture(d, w, dp, h);
            break;
        case Kind::kCounterTop:
            d.Box(-0.5 * w, -0.5 * dp, 0.0, 0.5 * w, 0.5 * dp, h);
            break;
        case Kind::kKitchenSink:
            OpenBasin(d, w, dp, 0.0, 0.16);
            d.Cyl(0.0, -0.5 * dp + 0.035, 0.015, 0.0, h, 8);
            d.Box(-0.015, -0.5 * dp + 0.05, h - 0.03, 0.015, -0.5 * dp + 0.2, h);
            break;
        case Kind::kBathSink:
            d.Cyl(0.0, -0.05, 0.08, 0.0, h - 0.16, 12);
            OpenBasin(d, w, dp, h - 0.16, h);
            break;
        case Kind::kRefrigerator:
            Refrigerator(d, w, dp, h, rng);
            break;
        case Kind::kToilet:
            Toilet(d, w, dp, h);
            break;
        case Kind::kBathtub:
            Bathtub(d, w, dp, h);
            break;
        case Kind::kShowerCurtain:
            d.Box(-0.5 * w, -0.01, h - 0.02, 0.5 * w, 0.01, h);
            mb.AddZigZag(-0.5 * w, 0.5 * w, -0.5 * dp, 0.0, h - 0.03, static_cast<int>(w / 0.08),
                         dp);
            break;
        case Kind::kCurtain:
            d.Box(-0.5 * w, -0.5 * dp, h - 0.02, 0.5 * w, -0.5 * dp + 0.02, h);
            mb.AddZigZag(-0.5 * w, 0.5 * w, -0.5 * dp + 0.01, 0.02, h - 0.03,
                         std::max(3, static_cast<int>(w / 0.07)), dp - 0.02);
            break;
        case Kind::kTvStand:
            TvStand(d, w, dp, h, shelves);
            break;
        case Kind::kOttoman:
            Legs(d, w, dp, 0.06, 0.02, 0.04, true);
            d.Box(-0.5 * w, -0.5 * dp, 0.06, 0.5 * w, 0.5 * dp, h - 0.08);
            d.Box(-0.5 * w + 0.01, -0.5 * dp + 0.01, h - 0.08, 0.5 * w - 0.01, 0.5 * dp - 0.01, h);
            break;
        case Kind::kTrashCan:
            d.Cyl(0, 0, 0.5 * w, 0.0, h, 16);
            break;
        case Kind::kWashingMachine:
            d.Box(-0.5 * w, -0.5 * dp, 0.0, 0.5 * w, 0.5 * dp - 0.03, h);
            d.Box(-0.2, 0.5 * dp - 0.03, 0.2, 0.2, 0.5 * dp, 0.6);
            break;
        case Kind::kRadiator:
            Radiator(d, w, dp, h);
            break;
    }
}

}  // namespace utto::synth::detail

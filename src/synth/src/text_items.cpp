#include "utto/synth/text_items.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <opencv2/imgproc.hpp>

#include "room_context.hpp"
#include "utto/core/error.hpp"
#include "utto/synth/labels.hpp"

namespace utto::synth {

using V3 = Eigen::Vector3d;

std::string_view TextItemKindName(TextItemKind kind) {
    switch (kind) {
        case TextItemKind::kCard:
            return "card";
        case TextItemKind::kBooklet:
            return "booklet";
        case TextItemKind::kPoster:
            return "poster";
        case TextItemKind::kDoorPlate:
            return "door_plate";
        case TextItemKind::kKeyboard:
            return "keyboard";
    }
    return "card";
}

double GlyphMask::InkFraction() const {
    if (coverage.empty()) return 0.0;
    size_t k = 0;
    for (uint8_t v : coverage) k += v >= 128 ? 1 : 0;
    return static_cast<double>(k) / static_cast<double>(coverage.size());
}

std::array<Eigen::Vector3d, 4> TextItem::Corners() const {
    return {origin, origin + width_m * right, origin + width_m * right + height_m * up,
            origin + height_m * up};
}

std::array<uint8_t, 3> TextItem::ColourAt(const Eigen::Vector3d& p) const {
    const Eigen::Vector3d d = p - origin;
    const double s = d.dot(right) / width_m, t = d.dot(up) / height_m;
    if (mask.width == 0 || !(s >= 0.0 && s <= 1.0 && t >= 0.0 && t <= 1.0)) return face_rgb;
    const double fx = std::clamp(s * mask.width - 0.5, 0.0, mask.width - 1.0);
    const double fy = std::clamp((1.0 - t) * mask.height - 0.5, 0.0, mask.height - 1.0);
    const int x0 = static_cast<int>(fx), y0 = static_cast<int>(fy);
    const int x1 = std::min(x0 + 1, mask.width - 1), y1 = std::min(y0 + 1, mask.height - 1);
    const double ax = fx - x0, ay = fy - y0;
    const double c =
        ((1 - ax) * (1 - ay) * mask.Coverage(x0, y0) + ax * (1 - ay) * mask.Coverage(x1, y0) +
         (1 - ax) * ay * mask.Coverage(x0, y1) + ax * ay * mask.Coverage(x1, y1)) /
        255.0;
    std::array<uint8_t, 3> out{};
    for (int k = 0; k < 3; ++k)
        out[size_t(k)] = static_cast<uint8_t>(
            std::lround(face_rgb[size_t(k)] + c * (ink_rgb[size_t(k)] - face_rgb[size_t(k)])));
    return out;
}

namespace {

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

/// The font scale whose capitals are `glyph_px` high, and the stroke thickness that goes with it.
double FontScale(double glyph_px) {
    int baseline = 0;
    const cv::Size unit = cv::getTextSize("H", kFont, 1.0, 1, &baseline);
    return glyph_px / static_cast<double>(unit.height);
}

int Thickness(double glyph_px) {
    return std::max(1, static_cast<int>(std::lround(glyph_px / 7.0)));
}

}  // namespace

double GlyphLineWidth(std::string_view line, double glyph_px) {
    int baseline = 0;
    return cv::getTextSize(std::string(line), kFont, FontScale(glyph_px), Thickness(glyph_px),
                           &baseline)
        .width;
}

GlyphMask RenderGlyphs(const std::vector<std::string>& lines, int mask_width, int mask_height,
                       double glyph_px, double line_px, int left_px, int top_px) {
    if (mask_width < 1 || mask_height < 1 || !(glyph_px > 0.0))
        throw core::Error("RenderGlyphs: the mask and the glyphs need a positive size");
    cv::Mat m(mask_height, mask_width, CV_8U, cv::Scalar(0));
    const double scale = FontScale(glyph_px);
    for (size_t i = 0; i < lines.size(); ++i) {
        const int baseline =
            top_px + static_cast<int>(std::lround(glyph_px + static_cast<double>(i) * line_px));
        cv::putText(m, lines[i], cv::Point(left_px, baseline), kFont, scale, cv::Scalar(255),
                    Thickness(glyph_px), cv::LINE_AA);
    }
    GlyphMask out;
    out.width = mask_width;
    out.height = mask_height;
    out.coverage.assign(m.datastart, m.dataend);
    return out;
}

namespace {

constexpr double kMaskPxPerGlyph = 20.0;  ///< mask pixels per capital height
constexpr double kLineSpacing = 1.8;      ///< baseline to baseline, in capital heights

/// The item's mask: its lines from the top-left margin of one capital, 20 pixels a capital.
void PrintMask(TextItem* it) {
    const double px = it->glyph_height_m / kMaskPxPerGlyph;
    const int mw = std::max(1, static_cast<int>(std::lround(it->width_m / px)));
    const int mh = std::max(1, static_cast<int>(std::lround(it->height_m / px)));
    it->mask = RenderGlyphs(it->lines, mw, mh, kMaskPxPerGlyph, kLineSpacing * kMaskPxPerGlyph,
                            static_cast<int>(kMaskPxPerGlyph), static_cast<int>(kMaskPxPerGlyph));
}

/// Face width and height (metres) that hold `lines` with capitals `glyph` high and a margin of one.
Eigen::Vector2d FaceFor(const std::vector<std::string>& lines, double glyph) {
    double widest = 0.0;
    for (const std::string& line : lines)
        widest = std::max(widest, GlyphLineWidth(line, kMaskPxPerGlyph));
    const auto n = static_cast<double>(lines.size());
    return {(widest / kMaskPxPerGlyph + 2.0) * glyph,
            (kLineSpacing * (n - 1.0) + 1.0 + 2.0) * glyph};
}

}  // namespace

namespace detail {
namespace {

struct Colour {
    const char* name;
    std::array<uint8_t, 3> rgb;
    bool light;  ///< printed in black; the dark ones in white
};

constexpr std::array<Colour, 9> kColours = {{{"white", {238, 238, 232}, true},
                                             {"black", {28, 28, 30}, false},
                                             {"red", {196, 32, 36}, false},
                                             {"green", {34, 130, 58}, false},
                                             {"blue", {34, 62, 170}, false},
                                             {"yellow", {236, 204, 44}, true},
                                             {"orange", {238, 132, 28}, true},
                                             {"purple", {112, 48, 140}, false},
                                             {"grey", {150, 150, 150}, true}}};

constexpr std::array<const char*, 16> kSurnames = {
    "SMITH",  "GARCIA", "NOVAK",  "ROSSI", "TANAKA", "KOWALSKI", "DUBOIS", "SILVA",
    "JENSEN", "OKAFOR", "MORENO", "BAUER", "PETROV", "NGUYEN",   "HANSEN", "COSTA"};
constexpr std::array<const char*, 12> kFirstNames = {
    "ana", "ben", "chloe", "dev", "emma", "finn", "gita", "hugo", "ines", "jon", "kai", "lena"};
constexpr std::array<const char*, 10> kPhrases = {"code is", "call me at", "pin",      "door code",
                                                  "room",    "meet at",    "wifi key", "new number",
                                                  "pass",    "gate"};

std::string Digits(core::Rng& rng, int n) {
    std::string s;
    for (int i = 0; i < n; ++i) s += static_cast<char>('0' + rng.Int(0, 9));
    return s;
}

std::string Letters(core::Rng& rng, int n) {
    std::string s;
    for (int i = 0; i < n; ++i) s += static_cast<char>('A' + rng.Int(0, 25));
    return s;
}

template <size_t N>
const char* Pick(core::Rng& rng, const std::array<const char*, N>& list) {
    return list[static_cast<size_t>(rng.Int(0, static_cast<int>(N) - 1))];
}

std::vector<std::string> DrawLines(TextItemKind kind, core::Rng& rng) {
    switch (kind) {
        case TextItemKind::kCard: {
            std::string number;
            for (int g = 0; g < 4; ++g) number += (g ? " " : "") + Digits(rng, 4);
            const std::string first = Letters(rng, 1);
            return {number, "VALID " + Digits(rng, 2) + "/" + Digits(rng, 2),
                    first + " " + Pick(rng, kSurnames)};
        }
        case TextItemKind::kBooklet: {
            const std::string surname = Pick(rng, kSurnames);
            return {"PASSPORT", "NO P" + Digits(rng, 7), surname + " " + Letters(rng, 1)};
        }
        case TextItemKind::kPoster: {
            const int n = rng.Int(3, 4);
            std::vector<std::string> lines;
            for (int i = 0; i < n; ++i) {
                const std::string who = Pick(rng, kFirstNames);
                const std::string what = Pick(rng, kPhrases);
                lines.push_back(who + ": " + what + " " + Digits(rng, rng.Int(3, 4)));
            }
            return lines;
        }
        case TextItemKind::kDoorPlate: {
            const std::string room = "ROOM " + Digits(rng, 3);
            const std::string first = Letters(rng, 1);
            return {room, first + " " + Pick(rng, kSurnames)};
        }
        case TextItemKind::kKeyboard: {
            std::vector<std::string> rows;
            for (int r = 0; r < 3; ++r) {
                std::string row;
                for (int k = 0; k < 10 - r; ++k) row += (k ? " " : "") + Letters(rng, 1);
                rows.push_back(row);
            }
            return rows;
        }
    }
    return {};
}

struct KindSpec {
    int label;
    double w0, w1, h0, h1;  ///< face size ranges, metres
    double g0, g1;          ///< capital height range, metres
    double thickness;
    bool on_wall;
};

KindSpec Spec(TextItemKind kind) {
    switch (kind) {
        case TextItemKind::kCard:
            return {nyu40::kOtherProp, 0.0856, 0.0856, 0.054, 0.054, 0.004, 0.005, 0.0008, false};
        case TextItemKind::kBooklet:
            return {nyu40::kBooks, 0.088, 0.088, 0.125, 0.125, 0.006, 0.008, 0.004, false};
        case TextItemKind::kPoster:
            return {nyu40::kPicture, 0.5, 0.8, 0.35, 0.55, 0.035, 0.06, 0.003, true};
        case TextItemKind::kDoorPlate:
            return {nyu40::kOtherProp, 0.2, 0.26, 0.09, 0.12, 0.022, 0.03, 0.006, true};
        case TextItemKind::kKeyboard:
            return {nyu40::kOtherProp, 0.44, 0.46, 0.13, 0.15, 0.01, 0.012, 0.02, false};
    }
    return {};
}

}  // namespace
}  // namespace detail

TextItem MakeTextPlate(const std::vector<std::string>& lines, double glyph_height_m,
                       double relief_m, double thickness_m) {
    if (lines.empty() || !(glyph_height_m > 0.0) || !(relief_m >= 0.0) || !(thickness_m > 0.0))
        throw core::Error("MakeTextPlate: lines, a positive glyph height and thickness required");
    TextItem it;
    it.kind = TextItemKind::kPoster;
    it.label = nyu40::kPicture;
    it.lines = lines;
    it.glyph_height_m = glyph_height_m;
    it.relief_m = relief_m;
    it.thickness_m = thickness_m;
    const Eigen::Vector2d face = FaceFor(lines, glyph_height_m);
    it.width_m = face.x();
    it.height_m = face.y();
    it.origin = Eigen::Vector3d::Zero();
    it.right = Eigen::Vector3d::UnitX();
    it.up = Eigen::Vector3d::UnitY();
    it.normal = Eigen::Vector3d::UnitZ();
    it.colour = "white";
    it.face_rgb = {238, 238, 232};
    it.ink_rgb = {18, 18, 20};
    PrintMask(&it);
    return it;
}

namespace detail {
namespace {

/// Size, glyphs and colours of an item of `kind` (its pose is set by the caller).
TextItem DrawItem(TextItemKind kind, core::Rng& rng) {
    const KindSpec spec = Spec(kind);
    TextItem it;
    it.kind = kind;
    it.label = spec.label;
    it.lines = DrawLines(kind, rng);
    it.width_m = rng.Uniform(spec.w0, spec.w1 + 1e-9);
    it.height_m = rng.Uniform(spec.h0, spec.h1 + 1e-9);
    it.thickness_m = spec.thickness;
    const Colour& c = kColours[static_cast<size_t>(rng.Int(0, int(kColours.size()) - 1))];
    it.colour = c.name;
    it.face_rgb = c.rgb;
    it.ink_rgb =
        c.light ? std::array<uint8_t, 3>{18, 18, 20} : std::array<uint8_t, 3>{248, 248, 246};
    // The capitals as drawn, shrunk until every line fits with a margin of one capital.
    double glyph = rng.Uniform(spec.g0, spec.g1);
    for (int k = 0; k < 40; ++k) {
        const Eigen::Vector2d need = FaceFor(it.lines, glyph);
        if (need.x() <= it.width_m && need.y() <= it.height_m) break;
        glyph *= 0.95;
    }
    it.glyph_height_m = glyph;
    PrintMask(&it);
    return it;
}

}  // namespace
}  // namespace detail

/// The mask in cells of two by two pixels, inked where at least two of the four are, each row's
/// runs of inked cells one box.
void BuildTextItem(const TextItem& it, MeshBuilder& mb) {
    Eigen::Isometry3d frame = Eigen::Isometry3d::Identity();
    frame.linear().col(0) = it.right;
    frame.linear().col(1) = it.up;
    frame.linear().col(2) = it.normal;
    frame.translation() = it.origin;
    mb.SetFrame(frame);
    mb.SetLabel(it.label, it.instance);
    mb.AddBox(V3(0.0, 0.0, -it.thickness_m), V3(it.width_m, it.height_m, 0.0), false);
    if (it.relief_m > 0.0) {
        const int cw = (it.mask.width + 1) / 2, ch = (it.mask.height + 1) / 2;
        const double sx = it.width_m / it.mask.width, sy = it.height_m / it.mask.height;
        auto inked = [&](int cx, int cy) {
            int k = 0;
            for (int dy = 0; dy < 2; ++dy)
                for (int dx = 0; dx < 2; ++dx) {
                    const int x = 2 * cx + dx, y = 2 * cy + dy;
                    k += x < it.mask.width && y < it.mask.height && it.mask.At(x, y) ? 1 : 0;
                }
            return k >= 2;
        };
        for (int cy = 0; cy < ch; ++cy) {
            const double top = it.height_m - 2.0 * cy * sy;
            const double bottom = std::max(0.0, top - 2.0 * sy);
            for (int cx = 0; cx < cw;) {
                if (!inked(cx, cy)) {
                    ++cx;
                    continue;
                }
                const int start = cx;
                while (cx < cw && inked(cx, cy)) ++cx;
                mb.AddBox(V3(2.0 * start * sx, bottom, 0.0),
                          V3(std::min(it.width_m, 2.0 * cx * sx), top, it.relief_m), false);
            }
        }
    }
    mb.SetFrame(Eigen::Isometry3d::Identity());
}

namespace detail {
namespace {

/// The objects whose top is a full slab things can lie on: tables, desks, counters.
std::vector<const RoomObject*> Supports(const Room& room) {
    std::vector<const RoomObject*> out;
    for (const RoomObject& o : room.objects) {
        if (o.label == nyu40::kTable || o.label == nyu40::kDesk || o.label == nyu40::kCounter)
            out.push_back(&o);
    }
    return out;
}

/// An item lying on a support's top: its footprint (z over [0, 1]: one level) and the support.
struct Flat {
    Obb box;
    const RoomObject* support;
};

/// Lays a horizontal item on a support's top (or, when none has room, on the floor).
bool PlaceFlat(RoomContext& ctx, core::Rng& rng, TextItem& it, std::vector<Flat>& flats) {
    const std::vector<const RoomObject*> supports = Supports(ctx.room);
    const Eigen::Vector2d half(0.5 * it.width_m, 0.5 * it.height_m);
    for (int t = 0; t < 60 && !supports.empty(); ++t) {
        const RoomObject& s = *supports[static_cast<size_t>(rng.Int(0, int(supports.size()) - 1))];
        const double turn = rng.Uniform(-0.6, 0.6);  // one draw per statement: see RoomContext
        const double flip = rng.Chance(0.5) ? std::numbers::pi : 0.0;
        const double yaw = s.yaw + turn + flip;
        const double r = half.norm() + 0.03;  // stays on the top whatever its angle
        const double ax = 0.5 * s.size.x() - r, ay = 0.5 * s.size.y() - r;
        if (ax < 0.0 || ay < 0.0) continue;
        const double lx = rng.Uniform(-ax, ax), ly = rng.Uniform(-ay, ay);
        const Eigen::Vector2d c = s.center.head<2>() + Rot(s.yaw, lx, ly);
        Obb box;
        box.c = c;
        box.half = half;
        box.yaw = yaw;
        box.z1 = 1.0;
        bool clash = false;
        for (const Flat& f : flats) clash |= f.support == &s && Overlap(box, f.box, 0.01);
        if (ctx.room.generator >= 2) {  // generator 2's clutter stands on the tops too
            const double top = s.center.z() + 0.5 * s.size.z();
            Obb at = box;
            at.z0 = top;
            at.z1 = top + it.thickness_m + 0.005;
            for (const RoomObject& o : ctx.room.objects) {
                if (o.instance == s.instance || o.center.z() + 0.5 * o.size.z() <= top) continue;
                clash |= Overlap(at, ObjectBox(o), 0.01);
            }
        }
        if (clash) continue;
        flats.push_back({box, &s});
        const double top = s.center.z() + 0.5 * s.size.z();
        it.normal = V3::UnitZ();
        it.right = V3(std::cos(yaw), std::sin(yaw), 0.0);
        it.up = it.normal.cross(it.right);
        it.origin = V3(c.x(), c.y(), top + it.thickness_m) - half.x() * it.right - half.y() * it.up;
        return true;
    }
    const double q = 0.5 * std::numbers::pi;
    const auto pose = ctx.layout.PlaceFree(rng, it.width_m, it.height_m, it.thickness_m, 0.05,
                                           {0.0, q, 2 * q, 3 * q});
    if (!pose) return false;
    it.normal = V3::UnitZ();
    it.right = V3(std::cos(pose->yaw), std::sin(pose->yaw), 0.0);
    it.up = it.normal.cross(it.right);
    it.origin =
        V3(pose->c.x(), pose->c.y(), it.thickness_m) - half.x() * it.right - half.y() * it.up;
    return true;
}

/// Generator 2 asks that the 40 cm in front of a wall item be free (no bookshelf side beside it,
/// no lamp before it), so that it can be seen; generator 1 did not, and its rooms stay as they
/// were.
bool OpenInFront(const RoomContext& ctx, int wall, const Obb& item) {
    if (ctx.room.generator < 2) return true;
    const Wall& wl = ctx.layout.walls()[static_cast<size_t>(wall)];
    Obb front = item;
    front.c = item.c + wl.n * (item.half.y() + 0.2);
    front.half.y() = 0.2;
    return ctx.layout.Fits(front, 0.0);
}

/// Hangs a vertical item on a wall: a door plate beside a door when one has room, else anywhere.
bool PlaceOnWall(RoomContext& ctx, core::Rng& rng, TextItem& it) {
    const double gap = 0.002;
    const double z0 =
        it.kind == TextItemKind::kDoorPlate ? rng.Uniform(1.4, 1.55) : rng.Uniform(1.15, 1.45);
    std::optional<Obb> placed;
    int wall = -1;
    if (it.kind == TextItemKind::kDoorPlate) {
        const auto& walls = ctx.layout.walls();
        for (int wi = 0; wi < static_cast<int>(walls.size()) && !placed; ++wi) {
            for (const Opening& o : walls[static_cast<size_t>(wi)].openings) {
                if (!o.door || placed) continue;
                for (const double s :
                     {o.s1 + 0.12 + 0.5 * it.width_m, o.s0 - 0.12 - 0.5 * it.width_m}) {
                    const Obb box = ctx.layout.AgainstWall(wi, s, it.width_m, it.thickness_m, z0,
                                                           it.height_m, gap);
                    if (!ctx.layout.Fits(box, 0.01) || !OpenInFront(ctx, wi, box)) continue;
                    ctx.layout.Occupy(box);
                    placed = box;
                    wall = wi;
                    break;
                }
            }
        }
    }
    for (int t = 0; !placed && t < (ctx.room.generator < 2 ? 1 : 20); ++t) {
        const auto pose = ctx.layout.PlaceAgainstWall(rng, it.width_m, it.thickness_m, z0,
                                                      it.height_m, gap, 0.03);
        if (!pose) return false;
        Obb box = ctx.layout.AgainstWall(pose->wall, 0.0, it.width_m, it.thickness_m, z0,
                                         it.height_m, gap);
        box.c = pose->c;
        if (!OpenInFront(ctx, pose->wall, box)) continue;  // its box stays occupied: harmless
        wall = pose->wall;
        placed = box;
    }
    if (!placed) return false;
    const Wall& wl = ctx.layout.walls()[static_cast<size_t>(wall)];
    it.normal = V3(wl.n.x(), wl.n.y(), 0.0);
    it.up = V3::UnitZ();
    it.right = it.up.cross(it.normal);
    const V3 face_centre(placed->c.x() + wl.n.x() * 0.5 * it.thickness_m,
                         placed->c.y() + wl.n.y() * 0.5 * it.thickness_m, z0 + 0.5 * it.height_m);
    it.origin = face_centre - 0.5 * it.width_m * it.right - 0.5 * it.height_m * it.up;
    return true;
}

}  // namespace

void AddTextItems(RoomContext& ctx, int count, double relief_m, core::Rng& rng) {
    constexpr std::array<TextItemKind, 5> kCycle = {
        TextItemKind::kPoster, TextItemKind::kCard, TextItemKind::kDoorPlate,
        TextItemKind::kBooklet, TextItemKind::kKeyboard};
    const int offset = rng.Int(0, 4);
    std::vector<Flat> flats;
    for (int k = 0; k < count; ++k) {
        const TextItemKind kind = kCycle[static_cast<size_t>((offset + k) % 5)];
        TextItem it = DrawItem(kind, rng);
        it.relief_m = relief_m;
        const bool ok =
            Spec(kind).on_wall ? PlaceOnWall(ctx, rng, it) : PlaceFlat(ctx, rng, it, flats);
        if (!ok) continue;
        it.instance = ctx.next_instance++;
        BuildTextItem(it, ctx.mb);
        RoomObject o;
        o.instance = it.instance;
        o.label = it.label;
        o.category = std::string(TextItemKindName(kind));
        const V3 c = it.origin + 0.5 * it.width_m * it.right + 0.5 * it.height_m * it.up -
                     0.5 * it.thickness_m * it.normal;
        o.center = c;
        o.size = V3(it.width_m, Spec(kind).on_wall ? it.thickness_m : it.height_m,
                    Spec(kind).on_wall ? it.height_m : it.thickness_m);
        o.yaw = std::atan2(it.right.y(), it.right.x());
        ctx.room.objects.push_back(o);
        ctx.room.text_items.push_back(std::move(it));
    }
}

}  // namespace detail
}  // namespace utto::synth

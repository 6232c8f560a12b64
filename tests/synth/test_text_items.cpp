// Text-bearing SynthRooms: the glyph masks, the items' placement and geometry (flat print, the
// relief measured by ray casts), the room without them unchanged, the audit's RGB frames.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>

#include "utto/core/error.hpp"
#include "utto/render/depth_renderer.hpp"
#include "utto/synth/audit_rgb.hpp"
#include "utto/synth/labels.hpp"
#include "utto/synth/room.hpp"

namespace {

using namespace utto::synth;

Room TextRoom(uint64_t seed, int items, double relief_mm) {
    RoomOptions o;
    o.seed = seed;
    o.text_items = items;
    o.text_relief_mm = relief_mm;
    return GenerateRoom(o);
}

Eigen::Vector3d Local(const TextItem& t, const Eigen::Vector3d& p) {
    const Eigen::Vector3d d = p - t.origin;
    return {d.dot(t.right), d.dot(t.up), d.dot(t.normal)};
}

TEST(GlyphMask, InkFollowsTheText) {
    const GlyphMask none = RenderGlyphs({}, 100, 40, 20.0, 36.0, 10, 10);
    EXPECT_EQ(none.InkFraction(), 0.0);
    const GlyphMask i = RenderGlyphs({"I"}, 100, 40, 20.0, 36.0, 10, 10);
    const GlyphMask w = RenderGlyphs({"WWW"}, 100, 40, 20.0, 36.0, 10, 10);
    EXPECT_GT(i.InkFraction(), 0.0);
    EXPECT_GT(w.InkFraction(), 3.0 * i.InkFraction());
    // Ink only right of the left margin and between the top margin and the baseline (+ stroke).
    for (int y = 0; y < w.height; ++y)
        for (int x = 0; x < w.width; ++x)
            if (w.At(x, y)) {
                EXPECT_GE(x, 8);
                EXPECT_GE(y, 8);
                EXPECT_LE(y, 33);
            }
    // Three letters are about three times as wide as one (the stroke's padding counted once).
    EXPECT_GT(GlyphLineWidth("WWW", 20.0), 2.5 * GlyphLineWidth("W", 20.0));
    EXPECT_LE(GlyphLineWidth("WWW", 20.0), 3.0 * GlyphLineWidth("W", 20.0));
}

TEST(TextPlate, HoldsItsTextWithAMarginOfOneCapital) {
    const TextItem plate = MakeTextPlate({"K7QPX", "3XWMA"}, 0.05, 0.004);
    EXPECT_DOUBLE_EQ(plate.glyph_height_m, 0.05);
    EXPECT_DOUBLE_EQ(plate.relief_m, 0.004);
    // Two lines 1.8 capitals apart, one capital of margin above and below.
    EXPECT_NEAR(plate.height_m, (1.8 + 1.0 + 2.0) * 0.05, 1e-12);
    const double text_w = GlyphLineWidth("K7QPX", 20.0) / 20.0 * 0.05;
    EXPECT_NEAR(plate.width_m, std::max(text_w, GlyphLineWidth("3XWMA", 20.0) / 20.0 * 0.05) + 0.1,
                1e-9);
    EXPECT_EQ(plate.mask.height, static_cast<int>(std::lround(plate.height_m / (0.05 / 20.0))));
    EXPECT_GT(plate.mask.InkFraction(), 0.05);
    EXPECT_NEAR(plate.right.cross(plate.up).dot(plate.normal), 1.0, 1e-12);
    EXPECT_THROW(MakeTextPlate({}, 0.05, 0.0), utto::core::Error);
    EXPECT_THROW(MakeTextPlate({"A"}, 0.0, 0.0), utto::core::Error);
}

TEST(TextItems, EveryKindIsPlacedWithItsStringsAndGlyphs) {
    int rooms_with_all = 0;
    for (uint64_t seed = 0; seed < 6; ++seed) {
        const Room room = TextRoom(seed, 5, 0.0);
        std::set<TextItemKind> kinds;
        for (const TextItem& t : room.text_items) {
            kinds.insert(t.kind);
            ASSERT_FALSE(t.lines.empty());
            for (const std::string& l : t.lines) EXPECT_FALSE(l.empty());
            EXPECT_GT(t.mask.InkFraction(), 0.01) << TextItemKindName(t.kind);
            EXPECT_LT(t.mask.InkFraction(), 0.5);
            EXPECT_GT(t.glyph_height_m, 0.002);
            EXPECT_LT(t.glyph_height_m * 2.0, t.height_m);
            // An orthonormal right-handed frame; wall items upright, the others lying flat.
            EXPECT_NEAR(t.right.cross(t.up).dot(t.normal), 1.0, 1e-9);
            if (t.kind == TextItemKind::kPoster || t.kind == TextItemKind::kDoorPlate)
                EXPECT_NEAR(t.up.z(), 1.0, 1e-9);
            else
                EXPECT_NEAR(t.normal.z(), 1.0, 1e-9);
            const int want = t.kind == TextItemKind::kPoster    ? nyu40::kPicture
                             : t.kind == TextItemKind::kBooklet ? nyu40::kBooks
                                                                : nyu40::kOtherProp;
            EXPECT_EQ(t.label, want);
            bool listed = false;
            for (const RoomObject& o : room.objects) listed |= o.instance == t.instance;
            EXPECT_TRUE(listed);
        }
        rooms_with_all += kinds.size() == 5 ? 1 : 0;
    }
    EXPECT_GE(rooms_with_all, 4) << "the five kinds should find a place in most rooms";
}

TEST(TextItems, FlatPrintIsAFlatBoxAndReliefStandsOutByItsHeight) {
    for (const double relief_mm : {0.0, 4.0}) {
        const Room room = TextRoom(2, 5, relief_mm);
        ASSERT_FALSE(room.text_items.empty());
        const std::vector<double>& inst = room.mesh.scalars.at("instance");
        const std::vector<double>& lab = room.mesh.scalars.at("label");
        for (const TextItem& t : room.text_items) {
            int64_t vertices = 0, raised = 0;
            for (int64_t v = 0; v < room.mesh.NumVertices(); ++v) {
                if (static_cast<int>(inst[size_t(v)]) != t.instance) continue;
                ++vertices;
                EXPECT_EQ(static_cast<int>(lab[size_t(v)]), t.label);
                const Eigen::Vector3d q =
                    Local(t, room.mesh.positions.row(v).transpose().cast<double>());
                EXPECT_GE(q.x(), -1e-5);
                EXPECT_LE(q.x(), t.width_m + 1e-5);
                EXPECT_GE(q.y(), -1e-5);
                EXPECT_LE(q.y(), t.height_m + 1e-5);
                const bool back = std::abs(q.z() + t.thickness_m) < 1e-5;
                const bool face = std::abs(q.z()) < 1e-5;
                const bool top = std::abs(q.z() - t.relief_m) < 1e-5;
                EXPECT_TRUE(back || face || top) << q.transpose();
                raised += top && !face ? 1 : 0;
            }
            EXPECT_GT(vertices, 0);
            if (relief_mm == 0.0)
                EXPECT_EQ(raised, 0);
            else
                EXPECT_GT(raised, 0);
        }
        // Ray casts straight at the face: over the print the first hit is `relief` nearer.
        const utto::render::DepthRenderer renderer(room.mesh);
        for (const TextItem& t : room.text_items) {
            const int cw = (t.mask.width + 1) / 2, ch = (t.mask.height + 1) / 2;
            int ink = 0, plain = 0;
            for (int cy = 0; cy < ch; cy += 3) {
                for (int cx = 0; cx < cw; cx += 3) {
                    int k = 0;
                    for (int d = 0; d < 4; ++d) {
                        const int x = 2 * cx + (d & 1), y = 2 * cy + (d >> 1);
                        k += x < t.mask.width && y < t.mask.height && t.mask.At(x, y) ? 1 : 0;
                    }
                    if (k != 0 && k != 4) continue;  // the cell's centre is unambiguous
                    if (2 * cx + 1 >= t.mask.width || 2 * cy + 1 >= t.mask.height) continue;
                    const double s = (2.0 * cx + 1.0) / t.mask.width * t.width_m;
                    const double u = t.height_m - (2.0 * cy + 1.0) / t.mask.height * t.height_m;
                    const Eigen::Vector3d o = t.origin + s * t.right + u * t.up + 0.5 * t.normal;
                    const double hit = renderer.CastRay(o, -t.normal);
                    ASSERT_GT(hit, 0.0);
                    const double expect = k == 4 ? 0.5 - t.relief_m : 0.5;
                    EXPECT_NEAR(hit, expect, 1e-4) << TextItemKindName(t.kind);
                    (k == 4 ? ink : plain) += 1;
                }
            }
            EXPECT_GT(ink, 0);
            EXPECT_GT(plain, 0);
        }
    }
}

TEST(TextItems, TheRestOfTheRoomIsTheRoomWithoutThem) {
    for (uint64_t seed : {0ULL, 4ULL}) {
        RoomOptions o;
        o.seed = seed;
        const Room plain = GenerateRoom(o);
        const Room text = TextRoom(seed, 5, 3.0);
        ASSERT_GT(text.mesh.NumVertices(), plain.mesh.NumVertices());
        EXPECT_TRUE(text.mesh.positions.topRows(plain.mesh.NumVertices()) == plain.mesh.positions);
        ASSERT_EQ(text.objects.size(), plain.objects.size() + text.text_items.size());
        for (size_t i = 0; i < plain.objects.size(); ++i)
            EXPECT_EQ(text.objects[i].instance, plain.objects[i].instance);
        EXPECT_EQ(text.attempts, plain.attempts);
        EXPECT_TRUE(plain.text_items.empty());
    }
}

TEST(TextItems, ColourAtMixesThePrintByItsCoverage) {
    const Room room = TextRoom(1, 5, 0.0);
    ASSERT_FALSE(room.text_items.empty());
    for (const TextItem& t : room.text_items) {
        int checked = 0;
        for (int y = 0; y < t.mask.height; y += 5) {
            for (int x = 0; x < t.mask.width; x += 5) {
                const double s = (x + 0.5) / t.mask.width * t.width_m;
                const double u = t.height_m - (y + 0.5) / t.mask.height * t.height_m;
                const auto c = t.ColourAt(t.origin + s * t.right + u * t.up);
                // At a pixel's centre: face and ink mixed by that pixel's coverage alone.
                const double w = t.mask.Coverage(x, y) / 255.0;
                for (int k = 0; k < 3; ++k)
                    EXPECT_NEAR(
                        c[size_t(k)],
                        t.face_rgb[size_t(k)] + w * (t.ink_rgb[size_t(k)] - t.face_rgb[size_t(k)]),
                        0.51);
                ++checked;
            }
        }
        EXPECT_GT(checked, 10);
        EXPECT_EQ(t.ColourAt(t.origin - t.right), t.face_rgb) << "off the face: the face colour";
    }
}

TEST(AuditRgb, AFrontalViewShowsTheItemInItsColours) {
    const Room room = TextRoom(2, 5, 0.0);
    const utto::render::DepthRenderer renderer(room.mesh);
    for (const TextItem& t : room.text_items) {
        // A camera 0.3 m in front of the face centre, looking at it, image x along `right`.
        const Eigen::Vector3d centre =
            t.origin + 0.5 * t.width_m * t.right + 0.5 * t.height_m * t.up;
        Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
        pose.linear().col(0) = t.right;
        pose.linear().col(1) = -t.up;
        pose.linear().col(2) = -t.normal;
        pose.translation() = centre + 0.3 * t.normal;
        utto::render::PinholeIntrinsics k;
        k.width = 160;
        k.height = 120;
        k.fx = k.fy = 200.0;
        k.cx = 79.5;
        k.cy = 59.5;
        const auto im = RenderAuditRgb(room, renderer, pose, k, 2);
        ASSERT_EQ(im.width, 160);
        // Every pixel whose ray meets the face inside it is a shaded face or ink colour: frontal,
        // so the shade is the full 1.0.
        int face = 0, ink = 0;
        for (int v = 50; v < 70; ++v) {  // 30 mm square: inside the smallest face
            for (int u = 70; u < 90; ++u) {
                const uint8_t* p = &im.rgb[(size_t(v) * 160 + size_t(u)) * 3];
                auto near = [&](const std::array<uint8_t, 3>& c) {
                    return std::abs(p[0] - c[0]) + std::abs(p[1] - c[1]) + std::abs(p[2] - c[2]) <=
                           6;
                };
                face += near(t.face_rgb) ? 1 : 0;
                ink += near(t.ink_rgb) ? 1 : 0;
            }
        }
        EXPECT_GT(face, 40) << TextItemKindName(t.kind);
        EXPECT_GT(face + ink, 200) << TextItemKindName(t.kind);  // of 400, the rest mixed edges
    }
}

}  // namespace

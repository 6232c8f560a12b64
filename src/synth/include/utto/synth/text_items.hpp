#pragma once
// Text-bearing items of SynthRooms, for the privacy audit (docs/privacy.md): planar things that
// carry known random strings (a bank card and a passport-like booklet on a table, a poster with
// chat-like lines and a door plate on a wall, a keyboard-like grid of keys on a desk). The print
// is albedo only (the mesh is flat) unless a relief is asked for: then the glyphs stand out of the
// face by that much, so that a depth camera sees them.

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace utto::synth {

enum class TextItemKind { kCard, kBooklet, kPoster, kDoorPlate, kKeyboard };

/// "card", "booklet", "poster", "door_plate", "keyboard".
std::string_view TextItemKindName(TextItemKind kind);

/// The print as an image of ink coverage (anti-aliased, 0 none to 255 full): row 0 is the top of
/// the face.
struct GlyphMask {
    int width = 0, height = 0;
    std::vector<uint8_t> coverage;  ///< row-major
    [[nodiscard]] uint8_t Coverage(int x, int y) const {
        return coverage[static_cast<size_t>(y) * static_cast<size_t>(width) +
                        static_cast<size_t>(x)];
    }
    /// Ink at pixel (x, y): at least half covered (what a relief embosses).
    [[nodiscard]] bool At(int x, int y) const { return Coverage(x, y) >= 128; }
    /// The share of pixels with ink.
    [[nodiscard]] double InkFraction() const;
};

/// One text item. Its printed face is the rectangle origin + s * right + t * up with s in
/// [0, width_m], t in [0, height_m] (right, up and normal a right-handed orthonormal frame; the
/// normal points out of the face, towards whoever reads it).
struct TextItem {
    int instance = 0;  ///< the mesh's "instance" of the item
    int label = 0;     ///< NYU40 id: picture (poster), books (booklet), otherprop
    TextItemKind kind = TextItemKind::kCard;
    std::vector<std::string> lines;  ///< the reference strings, top line first
    double glyph_height_m = 0.0;     ///< height of a capital letter
    double relief_m = 0.0;           ///< how far the ink stands out of the face (0: print only)
    double thickness_m = 0.0;        ///< of the item's body behind the face
    Eigen::Vector3d origin{0, 0, 0}, right{1, 0, 0}, up{0, 1, 0}, normal{0, 0, 1};
    double width_m = 0.0, height_m = 0.0;
    std::string colour;  ///< name of the face's colour (its dominant colour)
    std::array<uint8_t, 3> face_rgb{}, ink_rgb{};
    GlyphMask mask;  ///< the print over the whole face

    /// The face's corners in world coordinates: bottom-left, bottom-right, top-right, top-left.
    [[nodiscard]] std::array<Eigen::Vector3d, 4> Corners() const;
    /// The colour of the face at world point p: face and ink mixed by the coverage, interpolated
    /// bilinearly between the mask's pixel centres.
    [[nodiscard]] std::array<uint8_t, 3> ColourAt(const Eigen::Vector3d& p) const;
};

class MeshBuilder;

/// A text item standing alone (the relief sweep's): `lines` with capitals `glyph_height_m` high,
/// the face sized to the text with a margin of one capital, on the plane z = 0 facing +z with its
/// bottom-left corner at the origin, ink standing `relief_m` out of it, `thickness_m` deep.
TextItem MakeTextPlate(const std::vector<std::string>& lines, double glyph_height_m,
                       double relief_m, double thickness_m = 0.005);

/// Draws the item into `mb` (label and instance set to the item's): its body behind the face and,
/// with a relief, the ink standing out of it.
void BuildTextItem(const TextItem& item, MeshBuilder& mb);

/// The print of `lines` (left-aligned, one under the other) on a face of mask_width x
/// mask_height pixels, capitals `glyph_px` high, lines `line_px` apart from the top margin
/// `top_px` and the left margin `left_px`. OpenCV's Hershey simplex font.
GlyphMask RenderGlyphs(const std::vector<std::string>& lines, int mask_width, int mask_height,
                       double glyph_px, double line_px, int left_px, int top_px);

/// The width in pixels of `line` printed with capitals `glyph_px` high.
double GlyphLineWidth(std::string_view line, double glyph_px);

}  // namespace utto::synth

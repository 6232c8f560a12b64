// The built-in image encoder: shape, normalisation, translation invariance of constant regions,
// and sensitivity to depth structure (through the turbo colourisation).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "utto/core/error.hpp"
#include "utto/models/builtin_image_encoder.hpp"
#include "utto/models/colormap.hpp"

namespace {

using utto::models::BuiltinImageEncoder;
using utto::models::RgbImage;

RgbImage Ramp(int h, int w) {
    RgbImage im;
    im.height = h;
    im.width = w;
    im.rgb.resize(static_cast<size_t>(h) * w * 3);
    for (int r = 0; r < h; ++r)
        for (int c = 0; c < w; ++c)
            for (int ch = 0; ch < 3; ++ch)
                im.Pixel(r, c)[ch] = std::fmod(0.013f * r * (ch + 1) + 0.007f * c * (3 - ch), 1.0f);
    return im;
}

void PaintSquare(RgbImage* im, int r0, int c0, int side) {
    for (int r = r0; r < r0 + side; ++r)
        for (int c = c0; c < c0 + side; ++c) {
            im->Pixel(r, c)[0] = 0.2f;
            im->Pixel(r, c)[1] = 0.7f;
            im->Pixel(r, c)[2] = 0.4f;
        }
}

TEST(BuiltinImageEncoder, ShapeAndUnitRows) {
    const BuiltinImageEncoder enc;
    const auto f = enc.Encode(Ramp(240, 320));
    EXPECT_EQ(f.grid_h, 15);
    EXPECT_EQ(f.grid_w, 20);
    EXPECT_EQ(f.features.rows(), 300);
    EXPECT_EQ(f.features.cols(), utto::models::kBuiltinImageFeatureDim);
    for (int64_t i = 0; i < f.features.rows(); ++i)
        EXPECT_NEAR(f.features.row(i).norm(), 1.0f, 1e-5f);
    RgbImage black = Ramp(64, 64);
    std::fill(black.rgb.begin(), black.rgb.end(), 0.0f);
    EXPECT_EQ(enc.Encode(black).features.norm(), 0.0f);  // no depth anywhere: zero descriptors
}

TEST(BuiltinImageEncoder, ConstantRegionIsTranslationInvariant) {
    const BuiltinImageEncoder enc;
    RgbImage a = Ramp(160, 192);
    RgbImage b = Ramp(160, 192);
    PaintSquare(&a, 16, 16, 64);   // patches (1..4, 1..4)
    PaintSquare(&b, 64, 112, 64);  // patches (4..7, 7..10)
    const auto fa = enc.Encode(a);
    const auto fb = enc.Encode(b);
    // The patch at offset (1, 1) inside each square: its 2x window (8 px margin) stays inside.
    const auto da = fa.features.row(2 * fa.grid_w + 2);
    const auto db = fb.features.row(5 * fb.grid_w + 8);
    EXPECT_LT((da - db).norm(), 1e-6f);
    // And it is not the descriptor of the ramp around it (the test can fail).
    EXPECT_GT((da - fa.features.row(8 * fa.grid_w + 10)).norm(), 0.05f);
}

std::vector<float> DepthImage(int h, int w, int kind) {
    std::vector<float> d(static_cast<size_t>(h) * w);
    for (int r = 0; r < h; ++r)
        for (int c = 0; c < w; ++c) {
            float z = 3.0f;                                  // 0: flat wall facing the camera
            if (kind == 1) z = 1.0f + 4.0f * r / h;          // 1: slanted floor
            if (kind == 2) z = (c % 32 < 16) ? 1.5f : 3.5f;  // 2: depth steps (furniture edges)
            d[static_cast<size_t>(r) * w + c] = z;
        }
    return d;
}

TEST(BuiltinImageEncoder, DifferentDepthStructureGivesDifferentDescriptors) {
    const BuiltinImageEncoder enc;
    std::vector<Eigen::VectorXf> centre;
    for (int kind = 0; kind < 3; ++kind) {
        const std::vector<float> d = DepthImage(128, 128, kind);
        const auto f = enc.Encode(utto::models::ColorizeDepth(d.data(), 128, 128, 0.0f, 8.0f));
        centre.push_back(f.features.row(4 * f.grid_w + 4).transpose());
    }
    EXPECT_GT((centre[0] - centre[1]).norm(), 0.05f);
    EXPECT_GT((centre[0] - centre[2]).norm(), 0.2f);
    EXPECT_GT((centre[1] - centre[2]).norm(), 0.2f);
}

TEST(BuiltinImageEncoder, Factory) {
    EXPECT_NE(utto::models::MakeImageEncoder("builtin"), nullptr);
    EXPECT_THROW((void)utto::models::MakeImageEncoder("builtin:x"), utto::core::ConfigError);
    EXPECT_THROW((void)utto::models::MakeImageEncoder("dino"), utto::core::ConfigError);
    utto::models::BuiltinImageEncoderConfig bad;
    bad.patch = 1;
    EXPECT_THROW(bad.Validate(), utto::core::ConfigError);
}

}  // namespace

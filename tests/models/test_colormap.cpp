#include <gtest/gtest.h>

#include <limits>

#include "utto/core/error.hpp"
#include "utto/models/colormap.hpp"

namespace utto::models {
namespace {

TEST(Colormap, TurboRunsFromBlueThroughGreenToRed) {
    for (int i = 0; i <= 1000; ++i) {
        const Eigen::Vector3f c = Turbo(static_cast<float>(i) / 1000.0f);
        EXPECT_TRUE((c.array() >= 0.0f).all() && (c.array() <= 1.0f).all());
        if (i > 0) {
            EXPECT_LT((c - Turbo(static_cast<float>(i - 1) / 1000.0f)).cwiseAbs().maxCoeff(), 0.02f)
                << i;
        }
    }
    const Eigen::Vector3f blue = Turbo(0.15f), green = Turbo(0.5f), red = Turbo(0.9f);
    EXPECT_GT(blue.z(), blue.x());
    EXPECT_GT(blue.z(), 0.8f);
    EXPECT_GT(green.y(), 0.9f);
    EXPECT_GT(green.y(), green.x());
    EXPECT_GT(green.y(), green.z());
    EXPECT_GT(red.x(), 0.7f);
    EXPECT_LT(red.z(), 0.1f);
    EXPECT_LT(Turbo(0.0f).norm(), 0.3f);  // both ends are dark
    EXPECT_LT(Turbo(1.0f).norm(), 0.6f);
    EXPECT_EQ(Turbo(-3.0f), Turbo(0.0f));
    EXPECT_EQ(Turbo(7.0f), Turbo(1.0f));
    EXPECT_EQ(TurboRgb8(0.5f)[1], static_cast<uint8_t>(std::lround(Turbo(0.5f).y() * 255.0f)));
}

TEST(Colormap, ColorizeDepthBlacksOutMissingDepth) {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const std::vector<float> depth = {1.0f, 3.0f, 0.0f, nan, 2.0f, 5.0f};
    const RgbImage img = ColorizeDepth(depth.data(), 2, 3, 1.0f, 3.0f);
    ASSERT_EQ(img.rgb.size(), 18u);
    EXPECT_EQ(Eigen::Map<const Eigen::Vector3f>(img.Pixel(0, 0)), Turbo(0.0f));
    EXPECT_EQ(Eigen::Map<const Eigen::Vector3f>(img.Pixel(0, 1)), Turbo(1.0f));
    EXPECT_EQ(Eigen::Map<const Eigen::Vector3f>(img.Pixel(0, 2)), Eigen::Vector3f::Zero());
    EXPECT_EQ(Eigen::Map<const Eigen::Vector3f>(img.Pixel(1, 0)), Eigen::Vector3f::Zero());
    EXPECT_EQ(Eigen::Map<const Eigen::Vector3f>(img.Pixel(1, 1)), Turbo(0.5f));
    EXPECT_EQ(Eigen::Map<const Eigen::Vector3f>(img.Pixel(1, 2)), Turbo(1.0f));  // clamped
    EXPECT_THROW((void)ColorizeDepth(depth.data(), 2, 3, 2.0f, 2.0f), core::ConfigError);
}

}  // namespace
}  // namespace utto::models

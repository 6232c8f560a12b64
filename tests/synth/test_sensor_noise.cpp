#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "utto/core/error.hpp"
#include "utto/synth/mesh_builder.hpp"
#include "utto/synth/sensor_noise.hpp"

namespace {

using namespace utto::synth;

// A narrow camera so that every ray meets a fronto-parallel plane almost head on.
utto::render::PinholeIntrinsics Narrow() {
    utto::render::PinholeIntrinsics k;
    k.width = 200;
    k.height = 150;
    k.fx = k.fy = 2000.0;
    k.cx = 99.5;
    k.cy = 74.5;
    return k;
}

utto::render::DepthFrame PlaneFrame(double d, const utto::render::PinholeIntrinsics& k) {
    MeshBuilder mb(100.0);
    mb.AddQuad({-50, -50, d}, {100, 0, 0}, {0, 100, 0}, {0, 0, -1});
    return utto::render::DepthRenderer(mb.Build()).Render(Eigen::Isometry3d::Identity(), k);
}

// Oracle: mean and standard deviation of Quantise(z + sigma * N(0, 1)) by numerical integration.
std::pair<double, double> QuantisedGaussianMoments(const SensorNoise& n, double z, double sigma) {
    double m0 = 0, m1 = 0, m2 = 0;
    const int steps = 40001;
    for (int i = 0; i < steps; ++i) {
        const double x = -8.0 + 16.0 * i / (steps - 1);
        const double w = std::exp(-0.5 * x * x);
        const double q = n.Quantise(z + sigma * x);
        m0 += w;
        m1 += w * q;
        m2 += w * q * q;
    }
    const double mean = m1 / m0;
    return {mean, std::sqrt(m2 / m0 - mean * mean)};
}

TEST(SensorNoise, AxialNoiseAndQuantisationMatchTheModel) {
    const SensorNoise noise;
    const utto::render::PinholeIntrinsics k = Narrow();
    for (double z : {0.8, 1.5, 2.5, 3.5}) {
        const utto::render::DepthFrame ideal = PlaneFrame(z, k);
        double s1 = 0, s2 = 0;
        int64_t valid = 0, total = 0;
        for (uint64_t frame = 0; frame < 4; ++frame) {
            const std::vector<float> d = ApplySensorNoise(ideal, noise, 42, frame);
            for (float v : d) {
                ++total;
                if (v == 0.0F) continue;
                ++valid;
                s1 += v;
                s2 += static_cast<double>(v) * v;
                // Every value is on the disparity grid.
                const double disparity =
                    noise.focal_px * noise.baseline_m / v / noise.disparity_step_px;
                ASSERT_NEAR(disparity, std::round(disparity), 2e-3 * disparity) << "z " << z;
            }
        }
        const double mean = s1 / static_cast<double>(valid);
        const double sd = std::sqrt(s2 / static_cast<double>(valid) - mean * mean);
        const auto [mean_expected, sd_expected] =
            QuantisedGaussianMoments(noise, z, noise.AxialSigma(z, 0.0));
        EXPECT_NEAR(sd, sd_expected, 0.03 * sd_expected) << "z " << z;
        RecordProperty(
            "sd_mm_at_" + std::to_string(z),
            std::to_string(1000 * sd) + " (model " + std::to_string(1000 * sd_expected) + ")");
        EXPECT_NEAR(mean, mean_expected,
                    4.0 * sd_expected / std::sqrt(static_cast<double>(valid)) + 1e-5)
            << "z " << z;
        // The model itself: sigma grows with the square of depth (Nguyen et al. 2012).
        EXPECT_NEAR(noise.AxialSigma(z, 0.0), 0.0012 + 0.0019 * (z - 0.4) * (z - 0.4), 1e-12);
        // Random dropout only: the missing fraction is the dropout rate (binomial, 5 sigma).
        const double p = noise.dropout,
                     missing = 1.0 - static_cast<double>(valid) / static_cast<double>(total);
        EXPECT_NEAR(missing, p, 5.0 * std::sqrt(p * (1 - p) / static_cast<double>(total)))
            << "z " << z;
    }
    // Quantisation steps grow with the square of depth: dz = z^2 step / (f b).
    for (double z : {1.0, 2.0, 4.0}) {
        std::vector<double> levels;
        for (int i = 0; i <= 4000; ++i) {
            const double q = noise.Quantise(z - 0.1 + 0.2 * i / 4000.0);
            if (levels.empty() || q != levels.back()) levels.push_back(q);
        }
        ASSERT_GE(levels.size(), 3U);
        const double spacing = levels[levels.size() / 2 + 1] - levels[levels.size() / 2];
        EXPECT_NEAR(spacing, z * z * noise.disparity_step_px / (noise.focal_px * noise.baseline_m),
                    0.05 * spacing)
            << z;
    }
    EXPECT_NEAR(noise.Quantise(noise.Quantise(2.0)), noise.Quantise(2.0), 1e-12);
}

TEST(SensorNoise, DisabledIsTheIdentity) {
    SensorNoise noise;
    noise.enabled = false;
    const utto::render::DepthFrame ideal = PlaneFrame(2.0, Narrow());
    EXPECT_EQ(ApplySensorNoise(ideal, noise, 1, 2), ideal.depth);
}

TEST(SensorNoise, OutsideTheRangeIsMissing) {
    const SensorNoise noise;
    for (double z : {0.3, 4.8}) {
        const std::vector<float> d = ApplySensorNoise(PlaneFrame(z, Narrow()), noise, 3, 0);
        for (float v : d) ASSERT_EQ(v, 0.0F) << "z " << z;
    }
}

// A plane seen at about 77 degrees: pixels go missing with the probability of the linear
// grazing-angle ramp, computed per pixel from the ideal incidence angle.
TEST(SensorNoise, GrazingAnglesGoMissingAtTheModelledRate) {
    const SensorNoise noise;
    const utto::render::PinholeIntrinsics k = Narrow();
    MeshBuilder mb(100.0);
    const double tilt = 77.0 * std::numbers::pi / 180.0;
    const Eigen::Vector3d n(std::sin(tilt), 0.0, -std::cos(tilt));
    const Eigen::Vector3d p0(0, 0, 2.0), a(0, 1, 0), b = n.cross(a);
    mb.AddQuad(p0 - 30 * a - 30 * b, 60 * a, 60 * b, n);
    const utto::render::DepthFrame ideal =
        utto::render::DepthRenderer(mb.Build()).Render(Eigen::Isometry3d::Identity(), k);
    double expected = 0.0;
    int64_t missing = 0, total = 0;
    for (uint64_t frame = 0; frame < 4; ++frame) {
        const std::vector<float> d = ApplySensorNoise(ideal, noise, 5, frame);
        for (size_t i = 0; i < d.size(); ++i) {
            const double theta =
                std::acos(static_cast<double>(ideal.cos_incidence[i])) * 180.0 / std::numbers::pi;
            const double pg = std::clamp((theta - noise.grazing_start_deg) /
                                             (noise.grazing_end_deg - noise.grazing_start_deg),
                                         0.0, 1.0);
            expected += pg + (1.0 - pg) * noise.dropout;
            missing += d[i] == 0.0F ? 1 : 0;
            ++total;
        }
    }
    expected /= static_cast<double>(total);
    EXPECT_GT(expected, 0.3);
    EXPECT_NEAR(static_cast<double>(missing) / static_cast<double>(total), expected, 0.01);
}

// Materials: a plane tilted by `deg` (instance 1) rendered head on; the share of its pixels
// that return, per material, against the model's rule (|cos| bounds and the dark dropout).
double ReturnedShare(double deg, Material material, const SensorNoise& noise) {
    const utto::render::PinholeIntrinsics k = Narrow();
    MeshBuilder mb(100.0);
    mb.SetLabel(1, 1);
    const double tilt = deg * std::numbers::pi / 180.0;
    const Eigen::Vector3d n(std::sin(tilt), 0.0, -std::cos(tilt));
    const Eigen::Vector3d p0(0, 0, 2.0), a(0, 1, 0), b = n.cross(a);
    mb.AddQuad(p0 - 30 * a - 30 * b, 60 * a, 60 * b, n);
    const utto::render::DepthFrame ideal =
        utto::render::DepthRenderer(mb.Build()).Render(Eigen::Isometry3d::Identity(), k);
    const std::vector<Material> materials = {Material::kMatte, material};
    const std::vector<float> d = ApplySensorNoise(ideal, noise, 5, 0, &materials);
    int64_t back = 0;
    for (const float z : d) back += z > 0.0F ? 1 : 0;
    return static_cast<double>(back) / static_cast<double>(d.size());
}

TEST(SensorNoise, DarkAndSpecularSurfacesReturnOnlyTowardsTheirNormal) {
    SensorNoise noise;
    noise.dropout = 0.0;
    noise.lateral_sigma_px = 0.0;
    // Head on (cos 1): matte and specular return everything, dark loses dark_dropout.
    EXPECT_DOUBLE_EQ(ReturnedShare(0.0, Material::kMatte, noise), 1.0);
    EXPECT_DOUBLE_EQ(ReturnedShare(0.0, Material::kSpecular, noise), 1.0);
    EXPECT_NEAR(ReturnedShare(0.0, Material::kDark, noise), 1.0 - noise.dark_dropout, 0.01);
    // 20 deg (cos 0.94 < specular_min_cos, > dark_min_cos): specular is gone, dark returns.
    EXPECT_DOUBLE_EQ(ReturnedShare(20.0, Material::kMatte, noise), 1.0);
    EXPECT_DOUBLE_EQ(ReturnedShare(20.0, Material::kSpecular, noise), 0.0);
    EXPECT_NEAR(ReturnedShare(20.0, Material::kDark, noise), 1.0 - noise.dark_dropout, 0.01);
    // 65 deg (cos 0.42 < dark_min_cos, before the grazing ramp): only matte returns.
    ASSERT_GT(std::cos(65.0 * std::numbers::pi / 180.0), 0.0);
    ASSERT_LT(std::cos(65.0 * std::numbers::pi / 180.0), noise.dark_min_cos);
    EXPECT_DOUBLE_EQ(ReturnedShare(65.0, Material::kMatte, noise), 1.0);
    EXPECT_DOUBLE_EQ(ReturnedShare(65.0, Material::kDark, noise), 0.0);
    EXPECT_DOUBLE_EQ(ReturnedShare(65.0, Material::kSpecular, noise), 0.0);
}

// A depth step (1 m | 2 m): without lateral noise the two columns at the step go missing at
// the edge dropout rate; with lateral noise pixels near the step report the other side.
TEST(SensorNoise, DepthEdgesDropOutAndLateralNoiseBlursThem) {
    const utto::render::PinholeIntrinsics k = Narrow();
    MeshBuilder mb(100.0);
    mb.AddQuad({-50, -50, 1.0}, {50, 0, 0}, {0, 100, 0}, {0, 0, -1});
    mb.AddQuad({0, -50, 2.0}, {50, 0, 0}, {0, 100, 0}, {0, 0, -1});
    const utto::render::DepthFrame ideal =
        utto::render::DepthRenderer(mb.Build()).Render(Eigen::Isometry3d::Identity(), k);
    int step = -1;
    for (int u = 1; u < k.width; ++u) {
        if (ideal.depth[static_cast<size_t>(u)] != ideal.depth[static_cast<size_t>(u - 1)])
            step = u;
    }
    ASSERT_GT(step, 10);
    SensorNoise sharp;
    sharp.lateral_sigma_px = 0.0;
    sharp.dropout = 0.0;
    int64_t edge_missing = 0, edge_total = 0, far_missing = 0;
    for (uint64_t frame = 0; frame < 8; ++frame) {
        const std::vector<float> d = ApplySensorNoise(ideal, sharp, 9, frame);
        for (int v = 0; v < k.height; ++v) {
            for (int u = 0; u < k.width; ++u) {
                const bool miss = d[static_cast<size_t>(v * k.width + u)] == 0.0F;
                if (u == step || u == step - 1) {
                    edge_missing += miss ? 1 : 0;
                    ++edge_total;
                } else if (std::abs(u - step) > 2 && u > 0 && u < k.width - 1) {
                    far_missing += miss ? 1 : 0;
                }
            }
        }
    }
    EXPECT_NEAR(static_cast<double>(edge_missing) / static_cast<double>(edge_total),
                sharp.edge_dropout, 0.04);
    EXPECT_EQ(far_missing, 0);
    SensorNoise blur;
    blur.edge_dropout = 0.0;
    blur.dropout = 0.0;
    const std::vector<float> d = ApplySensorNoise(ideal, blur, 9, 0);
    int crossed = 0;
    for (int v = 0; v < k.height; ++v) {
        for (int u = 0; u < k.width; ++u) {
            const float got = d[static_cast<size_t>(v * k.width + u)];
            const bool far_side = got > 1.5F;
            if (far_side != (u >= step)) {
                ++crossed;
                EXPECT_LE(std::abs(u - step), 3) << u;
            }
        }
    }
    EXPECT_GT(crossed, k.height / 4);
}

TEST(SensorNoise, DeterministicPerSeedAndFrame) {
    const SensorNoise noise;
    const utto::render::DepthFrame ideal = PlaneFrame(2.0, Narrow());
    EXPECT_EQ(ApplySensorNoise(ideal, noise, 7, 3), ApplySensorNoise(ideal, noise, 7, 3));
    EXPECT_NE(ApplySensorNoise(ideal, noise, 7, 3), ApplySensorNoise(ideal, noise, 7, 4));
    EXPECT_NE(ApplySensorNoise(ideal, noise, 7, 3), ApplySensorNoise(ideal, noise, 8, 3));
}

TEST(SensorNoise, ValidateNamesTheField) {
    SensorNoise n;
    n.max_depth_m = 0.1;
    try {
        n.Validate();
        FAIL();
    } catch (const utto::core::ConfigError& e) {
        EXPECT_NE(std::string(e.what()).find("noise.max_depth_m"), std::string::npos);
    }
}

}  // namespace

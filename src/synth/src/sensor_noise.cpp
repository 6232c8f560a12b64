#include "utto/synth/sensor_noise.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "utto/core/error.hpp"
#include "utto/synth/random.hpp"

namespace utto::synth {
namespace {

void Check(bool ok, const char* field, double value, const char* bound) {
    if (!ok)
        throw core::ConfigError(std::string("noise.") + field + " = " + std::to_string(value) +
                                ": " + bound);
}

enum Stream : uint64_t {
    kShiftU = 0,
    kShiftV = 1,
    kEdge = 2,
    kGrazing = 3,
    kDropout = 4,
    kAxial = 5,
    kDark = 6
};

}  // namespace

void SensorNoise::Validate() const {
    Check(min_depth_m >= 0.0, "min_depth_m", min_depth_m, "must be >= 0");
    Check(max_depth_m > min_depth_m, "max_depth_m", max_depth_m, "must be > min_depth_m");
    Check(axial_a_m >= 0.0, "axial_a_m", axial_a_m, "must be >= 0");
    Check(axial_b_per_m >= 0.0, "axial_b_per_m", axial_b_per_m, "must be >= 0");
    Check(axial_angle_m >= 0.0, "axial_angle_m", axial_angle_m, "must be >= 0");
    Check(lateral_sigma_px >= 0.0 && lateral_sigma_px <= 5.0, "lateral_sigma_px", lateral_sigma_px,
          "must be in [0, 5]");
    Check(baseline_m > 0.0, "baseline_m", baseline_m, "must be > 0");
    Check(focal_px > 0.0, "focal_px", focal_px, "must be > 0");
    Check(disparity_step_px >= 0.0, "disparity_step_px", disparity_step_px, "must be >= 0");
    Check(grazing_start_deg >= 0.0 && grazing_start_deg < grazing_end_deg, "grazing_start_deg",
          grazing_start_deg, "must be in [0, grazing_end_deg)");
    Check(grazing_end_deg <= 90.0, "grazing_end_deg", grazing_end_deg, "must be <= 90");
    Check(edge_jump_rel > 0.0, "edge_jump_rel", edge_jump_rel, "must be > 0");
    Check(edge_dropout >= 0.0 && edge_dropout <= 1.0, "edge_dropout", edge_dropout,
          "must be in [0, 1]");
    Check(dropout >= 0.0 && dropout <= 1.0, "dropout", dropout, "must be in [0, 1]");
    Check(dark_min_cos >= 0.0 && dark_min_cos <= 1.0, "dark_min_cos", dark_min_cos,
          "must be in [0, 1]");
    Check(dark_dropout >= 0.0 && dark_dropout <= 1.0, "dark_dropout", dark_dropout,
          "must be in [0, 1]");
    Check(specular_min_cos >= 0.0 && specular_min_cos <= 1.0, "specular_min_cos", specular_min_cos,
          "must be in [0, 1]");
}

double SensorNoise::AxialSigma(double z, double theta) const {
    const double t = std::min(theta, 0.5 * std::numbers::pi - 1e-3);
    const double g = 0.5 * std::numbers::pi - t;
    return axial_a_m + axial_b_per_m * (z - axial_c_m) * (z - axial_c_m) +
           axial_angle_m / std::sqrt(z) * t * t / (g * g);
}

double SensorNoise::Quantise(double z) const {
    if (disparity_step_px <= 0.0 || z <= 0.0) return z;
    const double fb = focal_px * baseline_m;
    const double d = std::round(fb / z / disparity_step_px) * disparity_step_px;
    return d > 0.0 ? fb / d : 0.0;
}

std::vector<float> ApplySensorNoise(const render::DepthFrame& ideal, const SensorNoise& noise,
                                    uint64_t seed, uint64_t frame_index,
                                    const std::vector<Material>* materials) {
    if (!noise.enabled) return ideal.depth;
    noise.Validate();
    const int W = ideal.width, H = ideal.height;
    std::vector<float> out(ideal.depth.size(), 0.0F);
    const uint64_t frame_key = core::HashCombine(seed, frame_index);
    const double cos_start = std::cos(noise.grazing_start_deg * std::numbers::pi / 180.0);
    const double g0 = noise.grazing_start_deg * std::numbers::pi / 180.0,
                 g1 = noise.grazing_end_deg * std::numbers::pi / 180.0;
    const float* depth = ideal.depth.data();
    // Lateral shift: round(sigma * N(0, 1)) drawn from its cumulative table with one uniform.
    constexpr int kMaxShift = 6;
    double shift_cdf[2 * kMaxShift + 1];
    for (int s = -kMaxShift; s <= kMaxShift; ++s) {
        const double x = noise.lateral_sigma_px > 0.0 ? (s + 0.5) / noise.lateral_sigma_px
                                                      : (s >= 0 ? 1e9 : -1e9);
        shift_cdf[s + kMaxShift] = 0.5 * std::erfc(-x / std::sqrt(2.0));
    }
    auto shift = [&shift_cdf](double uniform) {
        int s = -kMaxShift;
        while (s < kMaxShift && uniform >= shift_cdf[s + kMaxShift]) ++s;
        return s;
    };
    auto edge = [&](int u, int v, float z) {
        const float jump = static_cast<float>(noise.edge_jump_rel) * z;
        const int nu[4] = {u - 1, u + 1, u, u};
        const int nv[4] = {v, v, v - 1, v + 1};
        for (int j = 0; j < 4; ++j) {
            if (nu[j] < 0 || nu[j] >= W || nv[j] < 0 || nv[j] >= H) continue;
            const float zn = depth[static_cast<size_t>(nv[j]) * static_cast<size_t>(W) +
                                   static_cast<size_t>(nu[j])];
            if (zn <= 0.0F || std::abs(zn - z) > jump) return true;
        }
        return false;
    };
    tbb::parallel_for(tbb::blocked_range<int>(0, H, 8), [&](const tbb::blocked_range<int>& rows) {
        for (int v = rows.begin(); v < rows.end(); ++v) {
            for (int u = 0; u < W; ++u) {
                const size_t i =
                    static_cast<size_t>(v) * static_cast<size_t>(W) + static_cast<size_t>(u);
                const uint64_t key = core::HashCombine(frame_key, i);
                auto unit = [key](uint64_t stream) {
                    return core::BitsToUnit(core::Mix64(core::HashCombine(key, stream)));
                };
                // Lateral noise: the pixel reports the depth of a jittered sample position.
                int su = u, sv = v;
                if (noise.lateral_sigma_px > 0.0) {
                    su = std::clamp(u + shift(unit(kShiftU)), 0, W - 1);
                    sv = std::clamp(v + shift(unit(kShiftV)), 0, H - 1);
                }
                const size_t s =
                    static_cast<size_t>(sv) * static_cast<size_t>(W) + static_cast<size_t>(su);
                const float z = depth[s];
                if (z <= 0.0F || z < noise.min_depth_m || z > noise.max_depth_m) continue;
                if (noise.edge_dropout > 0.0 && edge(su, sv, z) && unit(kEdge) < noise.edge_dropout)
                    continue;
                const double c = ideal.cos_incidence[s];
                double theta = 0.0;
                if (c < cos_start) {
                    theta = std::acos(std::clamp(c, 0.0, 1.0));
                    if (unit(kGrazing) < (theta - g0) / (g1 - g0)) continue;
                } else {
                    theta = std::acos(std::min(c, 1.0));
                }
                if (unit(kDropout) < noise.dropout) continue;
                if (materials && !ideal.instance.empty()) {
                    const auto inst = static_cast<size_t>(std::max(0, ideal.instance[s]));
                    const Material m =
                        inst < materials->size() ? (*materials)[inst] : Material::kMatte;
                    if (m == Material::kSpecular && c < noise.specular_min_cos) continue;
                    if (m == Material::kDark &&
                        (c < noise.dark_min_cos || unit(kDark) < noise.dark_dropout))
                        continue;
                }
                const double noisy = z + noise.AxialSigma(z, theta) *
                                             core::NormalFromKey(core::HashCombine(key, kAxial));
                out[i] = static_cast<float>(noise.Quantise(noisy));
            }
        }
    });
    return out;
}

}  // namespace utto::synth

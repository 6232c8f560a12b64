#pragma once
// A structured-light depth sensor (Kinect v1 / Structure Sensor class) applied to ideal depth:
// lateral jitter, missing data at depth edges, at grazing angles, outside the range and at
// random, axial noise growing with the square of depth (Nguyen, Izadi, Lovell 2012) and
// disparity quantisation (Khoshelham, Elberink 2012). Deterministic in (seed, frame).

#include <cstdint>
#include <vector>

#include "utto/render/depth_renderer.hpp"
#include "utto/synth/room.hpp"

namespace utto::synth {

struct SensorNoise {
    bool enabled = true;        ///< false: the ideal depth is returned unchanged
    double min_depth_m = 0.4;   ///< closer returns are missing
    double max_depth_m = 4.5;   ///< farther returns are missing
    double axial_a_m = 0.0012;  ///< sigma_z = a + b (z - c)^2 + angle term (Nguyen 2012)
    double axial_b_per_m = 0.0019;
    double axial_c_m = 0.4;
    double axial_angle_m = 0.0001;     ///< angle term: k / sqrt(z) * theta^2 / (pi/2 - theta)^2
    double lateral_sigma_px = 0.5;     ///< std of the per-pixel sampling shift (pixels)
    double baseline_m = 0.075;         ///< projector-camera baseline for disparity
    double focal_px = 577.6;           ///< the IR camera's native focal length (disparity units)
    double disparity_step_px = 0.125;  ///< disparity resolution (1/8 pixel); 0 = no quantisation
    double grazing_start_deg = 70.0;   ///< dropout probability rises linearly from here ...
    double grazing_end_deg = 85.0;     ///< ... to 1 here
    double edge_jump_rel = 0.05;  ///< a neighbour this much nearer/farther (relative) is an edge
    double edge_dropout = 0.7;    ///< chance that an edge pixel is missing
    double dropout = 0.005;       ///< chance that any pixel is missing
    /// Dark surfaces (Material::kDark) return only while |cos incidence| >= this, and then lose
    /// `dark_dropout` of their pixels; specular ones only while it is >= specular_min_cos.
    double dark_min_cos = 0.5;
    double dark_dropout = 0.25;
    double specular_min_cos = 0.97;
    /// Throws ConfigError naming the field and the bound.
    void Validate() const;
    /// Axial standard deviation (m) at depth z (m) and incidence angle theta (rad).
    [[nodiscard]] double AxialSigma(double z, double theta) const;
    /// Depth after disparity quantisation: d = f b / z rounded to disparity_step_px.
    [[nodiscard]] double Quantise(double z) const;
};

/// Noisy depth (metres, 0 = missing) from an ideal frame; `seed` and `frame_index` pick the noise.
/// `materials`, when given, holds the material of each instance id (InstanceMaterials); pixels of
/// instances beyond it, or without it, are matte.
std::vector<float> ApplySensorNoise(const render::DepthFrame& ideal, const SensorNoise& noise,
                                    uint64_t seed, uint64_t frame_index,
                                    const std::vector<Material>* materials = nullptr);

}  // namespace utto::synth

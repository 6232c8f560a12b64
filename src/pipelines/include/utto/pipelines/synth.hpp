#pragma once
// `utto synth`: generate labelled synthetic scenes and write them in the ScanNet export layout
// (see utto/synth/scannet_export.hpp). Splits: validation seeds 0-9999, train seeds
// 100000-199999; the built-in backbone trains on train seeds only.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "utto/render/camera.hpp"
#include "utto/synth/room.hpp"
#include "utto/synth/sensor_noise.hpp"
#include "utto/synth/trajectory.hpp"

namespace utto::pipelines {

/// Seed ranges of the two splits (inclusive).
inline constexpr uint64_t kSynthValidationFirst = 0, kSynthValidationLast = 9999;
inline constexpr uint64_t kSynthTrainFirst = 100000, kSynthTrainLast = 199999;

struct SynthConfig {
    std::string out_dir;       ///< scenes go to out_dir/synth_NNNNNN/
    uint64_t first_seed = 0;   ///< first scene's seed
    int count = 1;             ///< scenes with seeds first_seed, first_seed + 1, ...
    int threads = 0;           ///< worker threads (0 = all cores)
    std::string command_line;  ///< recorded in the run record
    synth::RoomOptions room;   ///< room.seed is set per scene
    synth::TrajectoryOptions trajectory;
    render::PinholeIntrinsics camera;
    synth::SensorNoise noise;
    /// Also an RGB frame per depth frame in SCENE/audit_rgb/N.png (synth/audit_rgb.hpp): for the
    /// privacy audit only; no other command reads them.
    bool audit_rgb = false;
    /// Throws ConfigError naming the field and the bound.
    void Validate() const;
};

struct SynthSummary {
    int scenes = 0;
    int64_t frames = 0;
    double seconds = 0.0;
    double valid_pixel_fraction = 0.0;  ///< over all written depth images
    std::vector<std::string> scene_dirs;
    /// One line: scenes, frames, time, valid pixels.
    [[nodiscard]] std::string BriefReport() const;
};

/// Generates and writes the scenes; nothing is left under out_dir on failure. `progress`
/// (optional) is called after each scene with (scene index, scene count).
SynthSummary RunSynth(const SynthConfig& config,
                      const std::function<void(int, int)>& progress = {});

/// Which split a seed belongs to: "validation", "train" or "other".
const char* SynthSplit(uint64_t seed);

}  // namespace utto::pipelines

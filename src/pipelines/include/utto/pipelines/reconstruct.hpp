#pragma once
// `utto reconstruct`: depth sequence -> tracked trajectory, TSDF mesh and run record
// (docs/method.md §1).

#include <array>
#include <functional>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>

#include "utto/recon/reconstructor.hpp"

namespace utto::pipelines {

struct ReconstructConfig {
    std::string input;
    std::string format = "auto";  ///< auto|tum|sens|scannet|synthrooms|7scenes|redwood|replica
    std::string out;
    std::optional<std::array<double, 4>> intrinsics;  ///< fx, fy, cx, cy override
    std::optional<double> depth_scale;                ///< override
    double max_depth = 5.0;                           ///< metres; farther depth is ignored
    int64_t first_frame = 0;                          ///< --frames a:b, half-open
    int64_t end_frame = -1;                           ///< -1 = to the end
    bool evaluate_ground_truth = false;               ///< --gt: ATE/RPE against the dataset poses
    std::string command_line;                         ///< recorded in run.json
    recon::Reconstructor::Options reconstruction;

    /// Throws ConfigError naming the field and bound.
    void Validate() const;
    /// The parameters for run.json (the reconstruction's options nested).
    [[nodiscard]] nlohmann::json ToJson() const;
};

struct ReconstructSummary {
    int64_t frames = 0, frames_dropped = 0;
    double seconds_total = 0, fps_track_integrate = 0;
    bool has_ate = false;
    double ate_rmse = 0;
    int64_t vertices = 0, triangles = 0;
    int fragments = 1;
    int loop_closures = 0;
    /// One line for the terminal.
    [[nodiscard]] std::string BriefReport() const;
};

/// Runs the reconstruction and writes OUT/mesh.ply, OUT/trajectory.txt and OUT/run.json (staged:
/// nothing is written on error). `progress` is told of each step's work
/// (recon::Reconstructor::Progress).
ReconstructSummary RunReconstruct(const ReconstructConfig& config,
                                  const recon::Reconstructor::Progress& progress = {});

}  // namespace utto::pipelines

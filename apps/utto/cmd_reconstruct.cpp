// `utto reconstruct`: depth-only reconstruction (docs/method.md §1).
#include <spdlog/spdlog.h>

#include <sstream>

#include "command_line.hpp"
#include "commands.hpp"
#include "depth_flags.hpp"
#include "progress.hpp"
#include "utto/core/error.hpp"
#include "utto/pipelines/reconstruct.hpp"
#include "utto/pipelines/threading.hpp"

namespace utto::app {
namespace {

struct ReconstructOptions {
    pipelines::ReconstructConfig config;
    std::string intrinsics;
    std::string frames;
    double depth_scale = 0;
    std::string world_frame = recon::WorldFrameName(recon::Reconstructor::Options{}.world_frame);
};

void ParseFrames(const std::string& text, pipelines::ReconstructConfig& c) {
    const auto colon = text.find(':');
    try {
        if (colon == std::string::npos) throw std::invalid_argument("no colon");
        const std::string a = text.substr(0, colon), b = text.substr(colon + 1);
        c.first_frame = a.empty() ? 0 : std::stoll(a);
        c.end_frame = b.empty() ? -1 : std::stoll(b);
    } catch (const std::exception&) {
        throw core::ConfigError("--frames = " + text +
                                ": expected a:b (half-open, either side may be empty)");
    }
}

}  // namespace

void RegisterReconstruct(CLI::App& app, const GlobalOptions& global) {
    auto opt = std::make_shared<ReconstructOptions>();
    auto* cmd = app.add_subcommand(
        "reconstruct", "Depth-only reconstruction: trajectory + mesh from a depth sequence");
    auto& c = opt->config;
    auto& r = c.reconstruction;
    cmd->add_option("--input", c.input, "Depth sequence (folder or .sens file)")->required();
    cmd->add_option("--format", c.format,
                    "auto|tum|sens|scannet|synthrooms|7scenes|redwood|replica")
        ->capture_default_str();
    cmd->add_option("--out", c.out, "Output folder (mesh.ply, trajectory.txt, run.json)")
        ->required();
    cmd->add_option("--intrinsics", opt->intrinsics, "fx,fy,cx,cy (overrides the format's)");
    cmd->add_option("--depth-scale", opt->depth_scale,
                    "raw depth / scale = metres (overrides the format's)");
    cmd->add_option("--voxel", r.tracker.tsdf.voxel_size, "TSDF voxel size in metres")
        ->capture_default_str();
    cmd->add_option("--max-depth", c.max_depth, "Ignore depth beyond this (m)")
        ->capture_default_str();
    cmd->add_option("--frames", opt->frames, "Frame range a:b (half-open)");
    cmd->add_option("--fragment-frames", r.fragments.frames_per_fragment, "Frames per fragment")
        ->capture_default_str();
    cmd->add_option("--loop-search", r.fragments.loop_search,
                    "Loop-closure candidates: spatial (fragments that overlap under the tracked "
                    "poses, ICP from the tracked relative pose) or all (every pair, FPFH + RANSAC)")
        ->capture_default_str()
        ->check(CLI::IsMember({"spatial", "all"}));
    cmd->add_flag("!--no-fragments", r.use_fragments,
                  "Skip fragments / pose graph / re-integration");
    cmd->add_flag("!--no-constant-velocity", r.tracker.constant_velocity,
                  "Predict each pose from the last one only");
    cmd->add_flag("!--no-reacquire", r.tracker.reacquire,
                  "After lost frames, do not also try the last tracked pose");
    cmd->add_option("--velocity-update-limit", r.tracker.velocity_update_limit,
                    "The predicting velocity follows each tracked step by at most this (m per "
                    "frame; 0 = unlimited: the velocity is the last step)")
        ->capture_default_str()
        ->check(CLI::NonNegativeNumber);
    cmd->add_option("--angular-velocity-update-limit", r.tracker.angular_velocity_update_limit_deg,
                    "Likewise for the rotation step (deg per frame; 0 = unlimited)")
        ->capture_default_str()
        ->check(CLI::NonNegativeNumber);
    cmd->add_option("--hold-release", r.tracker.hold_release_rmse,
                    "Re-align a frame without the degeneracy guard when the guarded fit's rmse "
                    "exceeds this x the last unguarded frame's (0 = never)")
        ->capture_default_str();
    cmd->add_option("--restart-jump", r.tracker.restart_jump,
                    "Re-align a frame from the last pose when its fit lies more than this (m) from "
                    "the prediction; keep the lower rmse (0 = never)")
        ->capture_default_str()
        ->check(CLI::NonNegativeNumber);
    cmd->add_option("--degeneracy-ratio", r.tracker.icp.degeneracy_ratio,
                    "ICP directions with eigenvalue below this fraction of the largest keep the "
                    "prediction (0 = off)")
        ->capture_default_str();
    cmd->add_option("--tracking-filter", r.tracker.bilateral_radius,
                    "Bilateral filter radius on the tracking depth (0 = off)")
        ->capture_default_str();
    cmd->add_option("--depth-weight", r.tracker.icp.depth_weight_reference,
                    "ICP residuals of points beyond this depth (m) are down-weighted by (z / "
                    "it)^-2 (0 = off)")
        ->capture_default_str();
    cmd->add_option("--tracking-width", r.tracker.max_tracking_width,
                    "Track on the first pyramid level at most this many pixels wide")
        ->capture_default_str();
    cmd->add_option("--world-frame", opt->world_frame,
                    "Frame of mesh.ply and trajectory.txt: gravity (Z up, floor at z = 0, walls "
                    "along X/Y, from the "
                    "mesh) or first-camera (the tracking frame)")
        ->check(CLI::IsMember({"gravity", "first-camera"}))
        ->capture_default_str();
    cmd->add_flag("--gt", c.evaluate_ground_truth,
                  "Evaluate ATE/RPE against the dataset's poses afterwards");
    cmd->callback([opt, &global]() {
        auto& cfg = opt->config;
        if (!opt->intrinsics.empty()) cfg.intrinsics = ParseIntrinsics(opt->intrinsics);
        if (opt->depth_scale != 0) cfg.depth_scale = opt->depth_scale;
        if (!opt->frames.empty()) ParseFrames(opt->frames, cfg);
        cfg.reconstruction.world_frame = recon::ParseWorldFrame(opt->world_frame);
        cfg.command_line = CommandLine();
        // One progress line per step: tracking, fragment registration, re-integration.
        const ProgressMode mode = DetectProgressMode(global.quiet);
        Progress track("reconstruct", "frames", mode);
        Progress registration("reconstruct registration", "fragments", mode);
        Progress reintegration("reconstruct reintegration", "frames", mode);
        const auto report = [&](recon::Reconstructor::Step step, int64_t done, int64_t total) {
            using Step = recon::Reconstructor::Step;
            Progress& p = step == Step::kTrack      ? track
                          : step == Step::kRegister ? registration
                                                    : reintegration;
            p.Update(done, total);
        };
        pipelines::ReconstructSummary summary;
        pipelines::RunInArena(global.threads,
                              [&] { summary = pipelines::RunReconstruct(cfg, report); });
        if (!global.quiet) spdlog::info("reconstruct: {}", summary.BriefReport());
    });
}

}  // namespace utto::app

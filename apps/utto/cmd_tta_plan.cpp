// utto tta-plan: write the test-time augmentations of a scene for an external backbone.
#include <spdlog/spdlog.h>

#include "command_line.hpp"
#include "commands.hpp"
#include "utto/pipelines/tta_plan.hpp"

namespace utto::app {

void RegisterTtaPlan(CLI::App& app, const GlobalOptions& global) {
    auto cfg = std::make_shared<pipelines::TtaPlanConfig>();
    CLI::App* cmd = app.add_subcommand(
        "tta-plan", "Write the M augmented scenes and plan.json for an external backbone");
    cmd->add_option("--scene", cfg->scene, "Scene PLY (mesh or point cloud; colours are ignored)")
        ->required()
        ->check(CLI::ExistingFile);
    cmd->add_option("--out", cfg->out_dir, "Output folder (plan.json, view_0.ply ...)")->required();
    cmd->add_option("--views", cfg->plan.views, "Number of augmentations M, identity first")
        ->capture_default_str();
    cmd->add_option("--seed", cfg->plan.seed, "Seed of the yaw jitter and the scales")
        ->capture_default_str();
    cmd->add_option("--scale-min", cfg->plan.scale_min, "Smallest isotropic scale")
        ->capture_default_str();
    cmd->add_option("--scale-max", cfg->plan.scale_max, "Largest isotropic scale")
        ->capture_default_str();
    cmd->add_flag("!--no-flips", cfg->plan.flips, "Do not mirror every second view");
    cmd->callback([cfg, &global]() {
        cfg->command_line = CommandLine();
        const pipelines::TtaPlanReport rep = pipelines::RunTtaPlan(*cfg);
        if (!global.quiet) {
            spdlog::info("{} views of {} vertices; plan: {}", rep.views, rep.vertices,
                         rep.plan_path);
            spdlog::info("{}",
                         "compute view_{m}.npy (V x d float32, same vertex order) for each "
                         "view_{m}.ply, then run utto refine");
        }
    });
}

}  // namespace utto::app

// utto phi: per-vertex image features of a scene (colourised depth renderings, docs/method.md
// §2.3).
#include <spdlog/spdlog.h>

#include "command_line.hpp"
#include "commands.hpp"
#include "utto/pipelines/phi_run.hpp"

namespace utto::app {

void RegisterPhi(CLI::App& app, const GlobalOptions& global) {
    auto config = std::make_shared<pipelines::PhiConfig>();
    CLI::App* cmd = app.add_subcommand(
        "phi", "Per-vertex image features (V x e .npy) from R depth renderings, for refine --phi");
    cmd->add_option("--scene", config->scene, "Scene PLY (mesh, or point cloud without faces)")
        ->required();
    cmd->add_option("--out", config->out, "Output .npy (float32, V x e); run record in OUT.json")
        ->required();
    cmd->add_option("--views", config->phi.views, "Number of renderings R")->capture_default_str();
    cmd->add_option("--image-encoder", config->image_encoder, "builtin | torchscript:MODEL.pt")
        ->capture_default_str();
    cmd->add_option("--width", config->phi.width, "Rendering width (px)")->capture_default_str();
    cmd->add_option("--height", config->phi.height, "Rendering height (px)")->capture_default_str();
    cmd->callback([config, &global] {
        config->threads = global.threads;
        config->command_line = CommandLine();
        const pipelines::PhiRunSummary s = pipelines::RunPhi(*config);
        if (!global.quiet) spdlog::info("{}", s.BriefReport(config->out));
    });
}

}  // namespace utto::app

// utto view: one self-contained HTML page (three.js and the scene inlined) of run folders.
#include <spdlog/spdlog.h>

#include <memory>

#include "commands.hpp"
#include "utto/view/page.hpp"

namespace utto::app {

void RegisterView(CLI::App& app, const GlobalOptions& global) {
    auto cfg = std::make_shared<view::ViewConfig>();
    auto* cmd = app.add_subcommand("view",
                                   "Write one offline HTML page of run folders (segment, "
                                   "reconstruct, ground): the scene with label, "
                                   "confidence, uncertainty, ground-truth and backbone-only "
                                   "colourings, goals, trajectory, point details");
    cmd->add_option("runs", cfg->runs,
                    "Run folders (labels.ply + run.json, trajectory.txt + mesh.ply, goals.json)")
        ->required();
    cmd->add_option("--out", cfg->out, "The page to write")->capture_default_str();
    cmd->add_option("--gt", cfg->ground_truth,
                    "Reference PLY with per-vertex label (default: metrics.json's, or the input "
                    "scene's labels)");
    cmd->add_option("--max-vertices", cfg->max_vertices,
                    "Larger scenes are decimated to at most this many vertices")
        ->capture_default_str();
    cmd->callback([cfg, &global] {
        const view::ViewSummary s = view::WriteViewPage(*cfg);
        if (global.quiet) return;
        spdlog::info("view: {}", s.BriefReport());
        spdlog::info("view: wrote {}", cfg->out);
    });
}

}  // namespace utto::app

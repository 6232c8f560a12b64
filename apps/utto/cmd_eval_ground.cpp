// utto eval-ground: the hit rate of candidate goal poses against a labelled reference (Table 3).
#include <spdlog/spdlog.h>

#include <iostream>
#include <memory>

#include "command_line.hpp"
#include "commands.hpp"
#include "utto/pipelines/eval_ground.hpp"

namespace utto::app {

void RegisterEvalGround(CLI::App& app, const GlobalOptions& global) {
    auto cfg = std::make_shared<pipelines::EvalGroundConfig>();
    auto* cmd = app.add_subcommand(
        "eval-ground", "Hit rate of `utto ground` goals against a labelled reference (Table 3)");
    cmd->add_option("--goals", cfg->goals,
                    "goals.json of `utto ground` (repeatable; scenes are summed)")
        ->required();
    cmd->add_option("--gt", cfg->gt, "Reference PLY with per-vertex label, one per --goals")
        ->required();
    cmd->add_option("--labelset", cfg->label_set,
                    "Resolves the goals' class names to reference ids")
        ->capture_default_str();
    cmd->add_option("--hit-radius", cfg->hit_radius,
                    "A hit lies this close (m, floor plane) to the class")
        ->capture_default_str();
    cmd->add_option("--align", cfg->align,
                    "auto: goals on a `utto reconstruct --gt` mesh (through the segment run.json "
                    "beside the map) "
                    "are mapped into the reference frame; run: require that; none: as written")
        ->check(CLI::IsMember({"auto", "run", "none"}))
        ->capture_default_str();
    cmd->add_option("--run", cfg->run_record,
                    "The reconstruct run.json whose alignment maps the goals");
    cmd->add_option("--method", cfg->method, "The row's name in the table");
    cmd->add_option("--out", cfg->out, "metrics.json to write")->required();
    cmd->callback([cfg, &global]() {
        cfg->command_line = CommandLine();
        const pipelines::EvalGroundResult r = pipelines::RunEvalGround(*cfg);
        if (!global.quiet) std::cout << r.markdown;
    });
}

}  // namespace utto::app

// utto refine: UTTO from per-view embeddings of an external backbone.
#include <spdlog/spdlog.h>

#include "commands.hpp"
#include "refine_flags.hpp"
#include "utto/pipelines/refine.hpp"

namespace utto::app {

void RegisterRefine(CLI::App& app, const GlobalOptions& global) {
    auto cfg = std::make_shared<pipelines::RefinePipelineConfig>();
    auto reliability = std::make_shared<std::string>(ToString(cfg->refine.tta.reliability));
    auto geo_graph = std::make_shared<std::string>("knn");
    CLI::App* cmd =
        app.add_subcommand("refine", "UTTO from per-view backbone embeddings (docs/method.md §2)");
    cmd->add_option("--scene", cfg->scene, "Scene PLY the plan was made from")
        ->required()
        ->check(CLI::ExistingFile);
    cmd->add_option("--plan", cfg->plan, "plan.json written by utto tta-plan")
        ->required()
        ->check(CLI::ExistingFile);
    cmd->add_option("--features", cfg->features_pattern,
                    "Per-view embeddings, e.g. 'DIR/view_{m}.npy' (V x d)")
        ->required();
    cmd->add_option("--text", cfg->text,
                    "Text embeddings T.npy: C x d, or C x K x d (averaged as a prompt ensemble)")
        ->required()
        ->check(CLI::ExistingFile);
    cmd->add_option("--classes", cfg->classes,
                    "Class list: one name per line, optional tab + integer id")
        ->required()
        ->check(CLI::ExistingFile);
    cmd->add_option("--phi", cfg->phi, "Optional image-encoder features PHI.npy (V x e) for E_sem")
        ->check(CLI::ExistingFile);
    cmd->add_option("--out", cfg->out_dir, "Output folder")->required();
    AddRefineOptions(cmd, cfg->refine, reliability.get(), geo_graph.get());
    cmd->callback([cfg, reliability, geo_graph, &global]() {
        PrepareRefineRun(*cfg, *reliability, *geo_graph, global);
        const pipelines::RefinePipelineReport r = pipelines::RunRefine(*cfg);
        if (global.quiet) return;
        const double total =
            r.timings.tta_s + r.timings.prototypes_s + r.timings.graphs_s + r.timings.solve_s;
        spdlog::info("{} vertices, {} classes, {} views; {}", r.vertices, r.classes, r.views,
                     r.solve.BriefReport());
        spdlog::info(
            "time: load {:.2f} s, refinement {:.2f} s (TTA {:.2f}, prototypes {:.2f}, graphs "
            "{:.2f}, solve {:.2f}), write {:.2f} s",
            r.load_s, total, r.timings.tta_s, r.timings.prototypes_s, r.timings.graphs_s,
            r.timings.solve_s, r.write_s);
        spdlog::info("mean uncertainty {:.3f}; {:.1f}% of labels changed by UTTO",
                     r.mean_uncertainty, 100.0 * r.changed_fraction);
        spdlog::info("outputs: {}/labels.ply, probs.npy, unary.npy, run.json", r.out_dir);
    });
}

}  // namespace utto::app

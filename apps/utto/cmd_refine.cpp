// utto refine: UTTO from per-view embeddings of an external backbone.
#include <spdlog/spdlog.h>
#include <unistd.h>

#include "command_line.hpp"
#include "commands.hpp"
#include "utto/pipelines/refine.hpp"

namespace utto::app {

void AddRefineOptions(CLI::App* cmd, RefineOptions& o, std::string* reliability, std::string* geo_graph) {
    cmd->add_option("--tau", o.tta.tau, "Logit scale: z = tau * cos(h, t)")->capture_default_str();
    cmd->add_option("--reliability", *reliability, "Reliability from the views: agreement, entropy or mutual_info")
        ->check(CLI::IsMember({"agreement", "entropy", "mutual_info"}))->capture_default_str();
    cmd->add_option("--w-min", o.weight.w_min, "Smallest data weight in W(rho) = w_min + (1 - w_min) rho^gamma")->capture_default_str();
    cmd->add_option("--gamma", o.weight.gamma, "Exponent gamma of W(rho)")->capture_default_str();
    cmd->add_option("--eta", o.eta, "Share of scene evidence in the adapted prototypes")->capture_default_str();
    cmd->add_option("--geo-graph", *geo_graph, "Geometric graph: knn or mesh (the faces' edges)")
        ->check(CLI::IsMember({"knn", "mesh"}))->capture_default_str();
    cmd->add_option("--geo-k", o.geo.k, "Neighbours per vertex in the geometric graph")->capture_default_str();
    cmd->add_option("--geo-sigma", o.geo.sigma, "sigma_g in metres (0 = median neighbour distance)")->capture_default_str();
    cmd->add_option("--sem-k", o.sem.k, "Neighbours per vertex in the feature graph")->capture_default_str();
    cmd->add_option("--sem-sigma", o.sem.sigma, "sigma_s (0 = median neighbour distance in phi)")->capture_default_str();
    cmd->add_option("--sem-radius", o.sem.radius, "Restrict feature neighbours to this spatial radius in metres (0 = off)")->capture_default_str();
    cmd->add_option("--sem-search-dims", o.sem.search_dims, "Principal components searched before exact re-ranking")->capture_default_str();
    cmd->add_option("--lambda-g", o.lambda_g, "Weight of geometric consistency E_geo")->capture_default_str();
    cmd->add_option("--lambda-s", o.lambda_s, "Weight of feature-space consistency E_sem")->capture_default_str();
    cmd->add_option("--cg-tol", o.cg.relative_tolerance, "Relative residual tolerance of the CG solve")->capture_default_str();
    cmd->add_option("--cg-max-iters", o.cg.max_iterations, "Maximum CG iterations")->capture_default_str();
}

void ApplyRefineStrings(RefineOptions& o, const std::string& reliability, const std::string& geo_graph) {
    o.tta.reliability = ParseReliabilityMode(reliability);
    o.geo.source = geo_graph == "mesh" ? GeometricGraphSource::kMeshEdges : GeometricGraphSource::kKnn;
}

void RegisterRefine(CLI::App& app, const GlobalOptions& global) {
    auto cfg = std::make_shared<pipelines::RefinePipelineConfig>();
    auto reliability = std::make_shared<std::string>(ToString(cfg->refine.tta.reliability));
    auto geo_graph = std::make_shared<std::string>("knn");
    CLI::App* cmd = app.add_subcommand("refine", "UTTO from per-view backbone embeddings (METHOD.md section 2)");
    cmd->add_option("--scene", cfg->scene, "Scene PLY the plan was made from")->required()->check(CLI::ExistingFile);
    cmd->add_option("--plan", cfg->plan, "plan.json written by utto tta-plan")->required()->check(CLI::ExistingFile);
    cmd->add_option("--features", cfg->features_pattern, "Per-view embeddings, e.g. 'DIR/view_{m}.npy' (V x d)")->required();
    cmd->add_option("--text", cfg->text, "Text embeddings T.npy: C x d, or C x K x d (averaged as a prompt ensemble)")->required()->check(CLI::ExistingFile);
    cmd->add_option("--classes", cfg->classes, "Class list: one name per line, optional tab + integer id")->required()->check(CLI::ExistingFile);
    cmd->add_option("--phi", cfg->phi, "Optional image-encoder features PHI.npy (V x e) for E_sem")->check(CLI::ExistingFile);
    cmd->add_option("--out", cfg->out_dir, "Output folder")->required();
    AddRefineOptions(cmd, cfg->refine, reliability.get(), geo_graph.get());
    cmd->callback([cfg, reliability, geo_graph, &global]() {
        ApplyRefineStrings(cfg->refine, *reliability, *geo_graph);
        cfg->threads = global.threads;
        cfg->command_line = CommandLine();
        if (!global.quiet && ::isatty(STDERR_FILENO)) {
            cfg->progress = [](const std::string& s) { spdlog::info("{}", s); };
        }
        const pipelines::RefinePipelineReport r = pipelines::RunRefine(*cfg);
        if (global.quiet) return;
        const double total = r.timings.tta_s + r.timings.prototypes_s + r.timings.graphs_s + r.timings.solve_s;
        spdlog::info("{} vertices, {} classes, {} views; {}", r.vertices, r.classes, r.views, r.solve.BriefReport());
        spdlog::info("time: load {:.2f} s, refinement {:.2f} s (TTA {:.2f}, prototypes {:.2f}, graphs {:.2f}, solve {:.2f}), write {:.2f} s",
                     r.load_s, total, r.timings.tta_s, r.timings.prototypes_s, r.timings.graphs_s, r.timings.solve_s, r.write_s);
        spdlog::info("mean uncertainty {:.3f}; {:.1f}% of labels changed by UTTO", r.mean_uncertainty, 100.0 * r.changed_fraction);
        spdlog::info("outputs: {}/labels.ply, probs.npy, unary.npy, run.json", r.out_dir);
    });
}

}  // namespace utto::app

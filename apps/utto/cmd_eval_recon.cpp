// `utto eval-recon`: accuracy / completeness / F-score of a mesh against a reference surface.
#include <spdlog/spdlog.h>

#include "command_line.hpp"
#include "commands.hpp"
#include "utto/pipelines/eval_recon.hpp"
#include "utto/pipelines/threading.hpp"

namespace utto::app {

void RegisterEvalRecon(CLI::App& app, const GlobalOptions& global) {
    auto cfg = std::make_shared<pipelines::EvalReconConfig>();
    auto* cmd = app.add_subcommand(
        "eval-recon", "Accuracy, completeness and F-score at 1, 2, 5 cm against a reference");
    cmd->add_option("--mesh", cfg->mesh, "Reconstructed mesh (PLY)")->required();
    cmd->add_option("--ref", cfg->reference, "Reference mesh or point cloud (PLY)")->required();
    cmd->add_option("--json", cfg->out_json, "Write the metrics to this JSON file");
    cmd->add_option("--spacing", cfg->metrics.sample_spacing, "Surface sample spacing (m)")
        ->capture_default_str();
    cmd->add_option("--align", cfg->align,
                    "auto: map a `utto reconstruct --gt` mesh.ply into the reference frame by the "
                    "alignment in the "
                    "run.json beside it (mesh.ply is in the run's own frame); run: require that; "
                    "none: compare as written")
        ->check(CLI::IsMember({"auto", "run", "none"}))
        ->capture_default_str();
    cmd->add_option("--run", cfg->run_record,
                    "The reconstruct run.json to take the alignment from (default: beside --mesh)");
    cmd->callback([cfg, &global]() {
        cfg->command_line = CommandLine();
        pipelines::EvalReconResult r;
        pipelines::RunInArena(global.threads, [&] { r = pipelines::RunEvalRecon(*cfg); });
        const recon::SurfaceMetrics& m = r.metrics;
        if (r.alignment.applied)
            std::printf("%s %s (%s; --align none compares it as written)\n", cfg->mesh.c_str(),
                        r.alignment.reason.c_str(), r.alignment.source.c_str());
        std::printf("accuracy mean %.4f m median %.4f m, completeness mean %.4f m median %.4f m\n",
                    m.accuracy_mean, m.accuracy_median, m.completeness_mean, m.completeness_median);
        for (const auto& s : m.scores)
            std::printf("  @%.0f cm: precision %.4f recall %.4f F-score %.4f\n", s.threshold * 100,
                        s.precision, s.recall, s.fscore);
    });
}

}  // namespace utto::app

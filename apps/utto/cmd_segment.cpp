// utto segment: open-vocabulary segmentation of a mesh or point cloud with frozen models + UTTO.
#include <spdlog/spdlog.h>

#include "commands.hpp"
#include "refine_flags.hpp"
#include "utto/pipelines/segment.hpp"

namespace utto::app {

void RegisterSegment(CLI::App& app, const GlobalOptions& global) {
    auto cfg = std::make_shared<pipelines::SegmentConfig>();
    auto reliability = std::make_shared<std::string>(ToString(cfg->refine.tta.reliability));
    auto geo_graph = std::make_shared<std::string>("knn");
    CLI::App* cmd = app.add_subcommand(
        "segment", "Open-vocabulary segmentation of a scene with frozen models and UTTO");
    cmd->add_option("--scene", cfg->scene,
                    "Scene PLY: a mesh or a point cloud (normals estimated when absent)")
        ->required();
    cmd->add_option(
           "--classes", cfg->classes,
           "scannet20|scannet40|scannet200|matterport21, a class-list FILE, or \"sofa,chair,...\"")
        ->capture_default_str();
    cmd->add_option("--out", cfg->out_dir, "Output folder")->required();
    cmd->add_option("--backbone", cfg->backbone,
                    "builtin, torchscript:MODEL.pt or cmd:'PROGRAM {in} {out}'")
        ->capture_default_str();
    cmd->add_option("--text-encoder", cfg->text_encoder,
                    "builtin, clip:MODEL.pt[,VOCAB] or table:T.npy[,NAMES]")
        ->capture_default_str();
    cmd->add_option("--image-encoder", cfg->image_encoder,
                    "builtin, torchscript:MODEL.pt, or none (no E_sem)")
        ->capture_default_str();
    cmd->add_option(
        "--phi", cfg->phi,
        "Precomputed image-encoder features PHI.npy (V x e) instead of --image-encoder");
    cmd->add_option("--templates", cfg->templates,
                    "single|clip7|clip80|FILE (default clip80; single with --no-utto)");
    cmd->add_flag("--no-utto", cfg->no_utto,
                  "Backbone only: single template, identity view, no refinement");
    cmd->add_flag("--as-cloud", cfg->as_cloud,
                  "Read only the vertex positions, as a point cloud (faces and normals ignored; "
                  "normals estimated and oriented)");
    cmd->add_option("--views", cfg->tta.views, "Number of TTA views M, identity first")
        ->capture_default_str();
    cmd->add_option("--seed", cfg->tta.seed, "Seed of the TTA plan")->capture_default_str();
    cmd->add_option("--backbone-timeout", cfg->backbone_timeout_s,
                    "cmd: backbone time limit per view (s)")
        ->capture_default_str();
    AddRefineOptions(cmd, cfg->refine, reliability.get(), geo_graph.get());
    cmd->callback([cfg, reliability, geo_graph, &global]() {
        PrepareRefineRun(*cfg, *reliability, *geo_graph, global);
        const pipelines::SegmentReport r = pipelines::RunSegment(*cfg);
        if (global.quiet) return;
        for (const auto& note : r.notes) spdlog::info("note: {}", note);
        spdlog::info("{} vertices, {} classes, {} views, {} templates", r.vertices, r.classes,
                     r.views, r.templates);
        spdlog::info(
            "time: read {:.2f} s, text {:.2f} s, backbone {:.2f} s, phi {:.2f} s, refinement "
            "{:.2f} s "
            "(TTA {:.2f}, prototypes {:.2f}, graphs {:.2f}, solve {:.2f}), write {:.2f} s",
            r.read_s, r.text_s, r.backbone_s, r.phi_s, r.refine_s, r.timings.tta_s,
            r.timings.prototypes_s, r.timings.graphs_s, r.timings.solve_s, r.write_s);
        spdlog::info("mean uncertainty {:.3f}; {:.1f}% of labels changed by UTTO",
                     r.mean_uncertainty, 100.0 * r.changed_fraction);
        spdlog::info(
            "outputs: {}/labels.ply, labels_palette.ply, uncertainty.ply, labels_top.png, "
            "uncertainty_top.png, "
            "probs.npy, unary.npy, run.json",
            r.out_dir);
    });
}

}  // namespace utto::app

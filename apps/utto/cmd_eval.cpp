// utto eval: score one prediction against one ground truth (docs/method.md §3).
#include <spdlog/spdlog.h>

#include <memory>

#include "command_line.hpp"
#include "commands.hpp"
#include "utto/pipelines/evaluate.hpp"
#include "utto/pipelines/threading.hpp"

namespace utto::app {

void RegisterEval(CLI::App& app, const GlobalOptions& global) {
    struct Options {
        std::string pred, gt, out;
        pipelines::EvalOptions eval;
    };
    auto opt = std::make_shared<Options>();
    auto* cmd = app.add_subcommand(
        "eval", "Score predictions against ground truth: mIoU, mAcc, confusion matrix");
    cmd->add_option("--pred", opt->pred,
                    "Prediction: PLY with per-vertex 'label', or one id per line (.txt)")
        ->required();
    cmd->add_option(
           "--gt", opt->gt,
           "Ground truth: PLY with per-vertex 'label' (ScanNet _vh_clean_2.labels.ply, SynthRooms "
           "_gt.ply), a Matterport segmentation mesh, a ScanNet _vh_clean_2.ply, or one id per "
           "line")
        ->required();
    cmd->add_option("--labelset", opt->eval.label_set,
                    "scannet20 | scannet40 | scannet200 | matterport21 | a label-set file")
        ->capture_default_str();
    cmd->add_option("--convention", opt->eval.convention, "scannet | openscene (docs/method.md §3)")
        ->capture_default_str();
    cmd->add_option("--max-dist", opt->eval.transfer.max_distance,
                    "Transfer distance cap in metres; farther reference vertices count as misses "
                    "(0 = no cap)")
        ->capture_default_str();
    cmd->add_option("--gt-format", opt->eval.gt_format,
                    "auto | labels | scannet-aggregation | matterport")
        ->capture_default_str();
    cmd->add_option(
        "--mapping", opt->eval.mapping,
        "scannetv2-labels.combined.tsv (scannet-aggregation) or Matterport category_mapping.tsv");
    cmd->add_option("--align", opt->eval.align,
                    "auto: a prediction on a `utto reconstruct --gt` mesh.ply (found through the "
                    "segment run.json beside "
                    "it) is mapped into the reference frame by the run's alignment; run: require "
                    "that; none: as written")
        ->check(CLI::IsMember({"auto", "run", "none"}))
        ->capture_default_str();
    cmd->add_option("--run", opt->eval.run_record,
                    "The reconstruct run.json whose alignment maps the prediction (e.g. segment "
                    "run on a subsampled mesh.ply)");
    cmd->add_option("--out", opt->out, "metrics.json to write")->required();
    cmd->callback([opt, &global]() {
        opt->eval.command_line = CommandLine();
        pipelines::EvalResult r;
        pipelines::RunInArena(global.threads, [&]() {
            r = pipelines::RunEval(opt->pred, opt->gt, opt->eval, opt->out);
        });
        if (!global.quiet && r.alignment.applied)
            spdlog::info("{}: {} ({})", opt->pred, r.alignment.reason, r.alignment.source);
        if (!global.quiet) {
            spdlog::info(
                "{}: {} ({} transfer{})", opt->out, r.metrics.BriefReport(), r.transfer_mode,
                r.transfer_mode == "nearest" ? ", " + r.transfer.BriefReport() : std::string());
        }
    });
}

}  // namespace utto::app

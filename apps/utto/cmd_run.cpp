// utto run: every method on every scene of a dataset split, sharded and resumable.
#include <spdlog/spdlog.h>

#include <memory>

#include "command_line.hpp"
#include "commands.hpp"
#include "progress.hpp"
#include "utto/core/error.hpp"
#include "utto/pipelines/results_index.hpp"
#include "utto/pipelines/run_split.hpp"
#include "utto/pipelines/threading.hpp"
#include "utto/view/page.hpp"

namespace utto::app {

void RegisterRun(CLI::App& app, const GlobalOptions& global) {
    struct Options {
        pipelines::RunOptions run;
        std::string shard = "0/1";
        pipelines::SegmentModelSpecs models;
        bool view = false;
    };
    auto opt = std::make_shared<Options>();
    auto* cmd = app.add_subcommand("run", "Run methods over a dataset split and score every scene");
    cmd->add_option("--dataset", opt->run.data.dataset, "synthrooms | scannet | matterport")
        ->required();
    cmd->add_option("--root", opt->run.data.root, "Dataset root folder")->required();
    cmd->add_option("--split", opt->run.data.split,
                    "Split name (finds the split list under --root)")
        ->capture_default_str();
    cmd->add_option("--split-file", opt->run.data.split_file,
                    "A split list (one scene or house per line)");
    cmd->add_option("--methods", opt->run.methods, "Comma-separated registered methods")
        ->required()
        ->delimiter(',');
    cmd->add_option("--labelsets", opt->run.label_sets,
                    "Comma-separated label sets (default: the dataset's Table 1 columns)")
        ->delimiter(',');
    cmd->add_option(
        "--mapping", opt->run.data.mapping,
        "scannetv2-labels.combined.tsv (ScanNet200) or category_mapping.tsv (Matterport)");
    cmd->add_option("--convention", opt->run.eval.convention, "scannet | openscene")
        ->capture_default_str();
    cmd->add_option("--max-dist", opt->run.eval.transfer.max_distance,
                    "Transfer distance cap in metres (0 = none)")
        ->capture_default_str();
    cmd->add_option("--out", opt->run.out, "Results folder")->required();
    cmd->add_option("--shard", opt->shard,
                    "This shard i/n (0 <= i < n); scene k goes to shard k mod n")
        ->capture_default_str();
    cmd->add_option("--backbone", opt->models.backbone, "Backbone of the segment/backbone methods")
        ->capture_default_str();
    cmd->add_option("--text-encoder", opt->models.text_encoder,
                    "Text encoder of the segment/backbone methods")
        ->capture_default_str();
    cmd->add_option("--image-encoder", opt->models.image_encoder,
                    "Image encoder (phi) of the segment method")
        ->capture_default_str();
    cmd->add_option("--fuse2d-inputs", opt->models.fuse2d_inputs,
                    "2D inputs of the fuse2d methods: DIR/SCENE_ID/{n}.png label maps (class "
                    "indices of the label set) or {n}.npy feature maps");
    cmd->add_option(
           "--ground", opt->run.ground,
           "Goal queries (e.g. chair,sofa,table,door): ground every prediction and score the goals")
        ->delimiter(',');
    cmd->add_flag("--resume", opt->run.resume,
                  "Continue a run: skip scenes whose DONE marker exists");
    cmd->add_flag("--view", opt->view,
                  "Write each finished scene's page (view.html, see `utto view`) and link it from "
                  "OUT/index.html");
    cmd->callback([opt, &global]() {
        pipelines::ParseShard(opt->shard, &opt->run.shard_index, &opt->run.shard_count);
        opt->run.threads = global.threads;
        opt->run.command_line = CommandLine();
        pipelines::RunSummary summary;
        const auto registry = pipelines::BuiltinMethods(opt->models);
        pipelines::ProgressFunction progress;
        Progress lines("run", "jobs", DetectProgressMode(global.quiet));
        if (!global.quiet) progress = [&lines](const std::string& line) { lines.Line(line); };
        pipelines::RunInArena(
            global.threads, [&]() { summary = pipelines::RunSplit(opt->run, registry, progress); });
        if (!global.quiet) spdlog::info("{}", summary.BriefReport());
        if (opt->view) {
            const int pages = view::WriteRunPages(opt->run.out, view::ViewConfig{}.max_vertices);
            pipelines::WriteResultsIndex(opt->run.out + "/index.html", {opt->run.out});
            lines.Line(std::to_string(pages) + " scene pages written; " + opt->run.out +
                       "/index.html links them");
        }
        if (summary.failed > 0) {
            throw core::Error(std::to_string(summary.failed) + " job(s) failed (first: " +
                              summary.failures.front() + "); fix and rerun with --resume");
        }
    });
}

}  // namespace utto::app

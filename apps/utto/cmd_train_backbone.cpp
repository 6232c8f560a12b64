// utto train-backbone: trains the built-in geometric backbone on SynthRooms train seeds only.
#include <spdlog/spdlog.h>

#include <memory>

#include "command_line.hpp"
#include "commands.hpp"
#include "progress.hpp"
#include "utto/pipelines/threading.hpp"
#include "utto/training/train_backbone.hpp"

namespace utto::app {

void RegisterTrainBackbone(CLI::App& app, const GlobalOptions& global) {
    auto cfg = std::make_shared<training::TrainBackboneConfig>();
    CLI::App* cmd = app.add_subcommand(
        "train-backbone",
        "Train the built-in geometric backbone (MLP on multi-scale voxel descriptors -> built-in "
        "text space) on SynthRooms train seeds generated in memory; writes the weights file.");
    cmd->add_option("--out", cfg->out,
                    "Weights file to write (e.g. src/models/data/builtin_backbone.bin)")
        ->required();
    cmd->add_option("--scenes", cfg->scenes, "Train scenes (seeds from --first-seed)")
        ->capture_default_str();
    cmd->add_option("--first-seed", cfg->first_seed, "First train seed (100000-199999)")
        ->capture_default_str();
    cmd->add_option("--seed", cfg->seed, "Seed of initialisation, augmentation and batch order")
        ->capture_default_str();
    cmd->add_option("--generator", cfg->generator,
                    "SynthRooms generator version of the train rooms (2: with clutter; 1: the "
                    "first version's rooms)")
        ->check(CLI::Range(1, synth::kLatestGenerator))
        ->capture_default_str();
    cmd->add_option("--epochs", cfg->epochs, "Epochs")->capture_default_str();
    cmd->add_option("--samples-per-scene", cfg->samples_per_scene, "Labelled points per scene")
        ->capture_default_str();
    cmd->add_option("--logit-scale", cfg->logit_scale, "Cosine-softmax scale in training (<= 100)")
        ->capture_default_str();
    cmd->add_option("--scan-share", cfg->scan_share,
                    "Share of the scenes taken as the part their default scan sees (a partial "
                    "map), in [0, 1]")
        ->capture_default_str();
    cmd->add_option("--normals", cfg->normals,
                    "Normals the descriptors read: estimated (from the positions alone, so meshes "
                    "and point clouds are described alike) or input")
        ->check(CLI::IsMember({"estimated", "input"}))
        ->capture_default_str();
    cmd->add_flag("--context", cfg->context,
                  "Append the object context to the descriptors: graph-based surface patches, "
                  "the objects left when floor, walls and ceiling are taken away, and the "
                  "distance to the nearest wall");
    cmd->add_option("--align-weight", cfg->align_weight,
                    "Weight of the term 1 - cos(embedding, its class prototype) added to the "
                    "cross-entropy (0 = off)")
        ->capture_default_str();
    cmd->callback([cfg, &global] {
        training::TrainBackboneConfig c = *cfg;
        c.command_line = CommandLine();
        training::TrainBackboneSummary s;
        {
            Progress scenes("train-backbone data", "scenes", DetectProgressMode(global.quiet));
            Progress steps("train-backbone", "steps", DetectProgressMode(global.quiet));
            training::TrainProgress progress;
            progress.scenes = [&scenes](int64_t done, int64_t total) {
                scenes.Update(done, total);
            };
            progress.steps = [&steps](int64_t done, int64_t total) { steps.Update(done, total); };
            pipelines::RunInArena(global.threads,
                                  [&] { s = training::RunTrainBackbone(c, progress); });
        }
        if (global.quiet) return;
        spdlog::info("train-backbone: {} samples from {} scenes in {:.1f} s; training {:.1f} s",
                     s.samples, c.scenes, s.data_seconds, s.train_seconds);
        for (size_t e = 0; e < s.epoch_loss.size(); ++e)
            spdlog::info("  epoch {:2d}: loss {:.4f}, train accuracy {:.4f}", e + 1,
                         s.epoch_loss[e], s.epoch_accuracy[e]);
        for (size_t v = 0; v < s.val_accuracy.size(); ++v)
            spdlog::info("  validation seed {}: point accuracy {:.4f}", c.val_seeds[v],
                         s.val_accuracy[v]);
        spdlog::info("train-backbone: wrote {}", c.out);
    });
}

}  // namespace utto::app

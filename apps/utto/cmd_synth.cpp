// utto synth: labelled synthetic rooms seen by a simulated structured-light depth camera,
// written in the ScanNet export layout.
#include <spdlog/spdlog.h>

#include <map>
#include <memory>
#include <string>

#include "command_line.hpp"
#include "commands.hpp"
#include "progress.hpp"
#include "utto/core/error.hpp"
#include "utto/pipelines/synth.hpp"

namespace utto::app {

void RegisterSynth(CLI::App& app, const GlobalOptions& global) {
    auto cfg = std::make_shared<pipelines::SynthConfig>();
    auto seed = std::make_shared<uint64_t>(0);
    auto first_seed = std::make_shared<uint64_t>(0);
    auto count = std::make_shared<int>(0);
    auto no_noise = std::make_shared<bool>(false);
    auto type = std::make_shared<std::string>();
    CLI::App* cmd = app.add_subcommand(
        "synth",
        "Generate labelled synthetic rooms and depth sequences in the ScanNet export layout "
        "(OUT/synth_NNNNNN/"
        "{depth,pose,intrinsic,SCENE_gt.ply,SCENE_observable.ply,SCENE_scanned.ply,scene.json}). "
        "Splits: validation seeds 0-9999, "
        "train seeds 100000-199999.");
    cmd->add_option("--out", cfg->out_dir, "Output folder")->required();
    auto* seed_opt = cmd->add_option("--seed", *seed, "Seed of one scene");
    auto* count_opt =
        cmd->add_option("--count", *count, "Number of scenes of a split (with --first-seed)")
            ->check(CLI::Range(1, 100000));
    auto* first_opt =
        cmd->add_option("--first-seed", *first_seed,
                        "First seed of a split (validation 0-9999, train 100000-199999)");
    seed_opt->excludes(count_opt)->excludes(first_opt);
    first_opt->needs(count_opt);
    count_opt->needs(first_opt);
    cmd->add_option("--frames", cfg->trajectory.frames, "Depth frames per scene")
        ->capture_default_str()
        ->check(CLI::Range(1, 100000));
    cmd->add_option("--width", cfg->camera.width, "Image width (intrinsics scale with it)")
        ->capture_default_str();
    cmd->add_option("--height", cfg->camera.height, "Image height (intrinsics scale with it)")
        ->capture_default_str();
    cmd->add_option("--view-knots", cfg->trajectory.knots_per_second,
                    "View-planning knots per second: 1 (a knot a second) or up to 10 (3: every "
                    "view a pan passes through is scored)")
        ->capture_default_str()
        ->check(CLI::Range(1, 10));
    cmd->add_option("--view-yaw", cfg->trajectory.view_yaw,
                    "Planned view directions: world (compass directions; default) or heading "
                    "(offsets from the walking direction)")
        ->transform(CLI::CheckedTransformer(std::map<std::string, synth::ViewYaw>{
            {"world", synth::ViewYaw::kWorld}, {"heading", synth::ViewYaw::kHeading}}));
    cmd->add_option("--max-frame-skip", cfg->trajectory.max_frame_skip,
                    "At most this many 30 Hz sensor frames between two frames (0: no cap; bigger "
                    "rooms are walked in part)")
        ->capture_default_str()
        ->check(CLI::NonNegativeNumber);
    cmd->add_option("--walk", cfg->trajectory.walk,
                    "How much of the walk round the frames cover: part (90% of one round), closed "
                    "(whole rounds, ending where the scan started: loop closures) or auto (closed "
                    "from 1000 frames on)")
        ->transform(CLI::CheckedTransformer(
            std::map<std::string, synth::WalkShape>{{"auto", synth::WalkShape::kAuto},
                                                    {"part", synth::WalkShape::kPart},
                                                    {"closed", synth::WalkShape::kClosed}}));
    cmd->add_flag("--no-noise", *no_noise, "Ideal depth: no sensor noise, no missing data");
    cmd->add_option("--generator", cfg->room.generator,
                    "Room generator version: 2 adds the clutter of real scans (books, boxes, "
                    "monitors, lamps, plants, bags... on tops, shelves, floors and walls); 1 draws "
                    "the rooms of the first version, byte for byte")
        ->capture_default_str()
        ->check(CLI::Range(1, synth::kLatestGenerator));
    cmd->add_option("--max-edge", cfg->room.max_edge_m,
                    "Longest edge of the reference mesh's grid-subdivided faces, m (vertex "
                    "spacing; 0.01-10)")
        ->capture_default_str()
        ->check(CLI::Range(0.01, 10.0));
    cmd->add_option("--text-items", cfg->room.text_items,
                    "Text-bearing items per room (posters, cards, door plates, booklets, keyboards "
                    "in turn) with known random strings, listed in scene.json (docs/privacy.md)")
        ->capture_default_str()
        ->check(CLI::Range(0, 50));
    cmd->add_option("--text-relief", cfg->room.text_relief_mm,
                    "How far the text items' glyphs stand out of their faces, mm (0: print only, "
                    "a flat mesh)")
        ->capture_default_str()
        ->check(CLI::Range(0.0, 50.0));
    cmd->add_flag("--audit-rgb", cfg->audit_rgb,
                  "Also an RGB frame per depth frame in SCENE/audit_rgb/ (the privacy audit's RGB "
                  "row; no other command reads them)");
    cmd->add_option("--room-type", *type,
                    "bedroom, office, living_room, kitchen or bathroom (default: from the seed)");
    cmd->callback([cfg, seed, first_seed, count, no_noise, type, &global] {
        pipelines::SynthConfig c = *cfg;
        const render::PinholeIntrinsics defaults;
        c.camera = defaults.Resized(cfg->camera.width, cfg->camera.height);
        c.camera.Validate();
        c.first_seed = *count > 0 ? *first_seed : *seed;
        c.count = *count > 0 ? *count : 1;
        c.noise.enabled = !*no_noise;
        c.threads = global.threads;
        if (!type->empty()) {
            c.room.type = synth::ParseRoomType(*type);
            if (!c.room.type)
                throw core::ConfigError(
                    "--room-type = " + *type +
                    ": expected bedroom, office, living_room, kitchen or bathroom");
        }
        c.command_line = CommandLine();
        Progress progress("synth", "scenes", DetectProgressMode(global.quiet));
        const pipelines::SynthSummary s =
            pipelines::RunSynth(c, [&progress](int i, int n) { progress.Update(i, n); });
        progress.Finish();
        if (!global.quiet) {
            spdlog::info("{}", s.BriefReport());
            spdlog::info("synth: outputs under {} ({})", c.out_dir,
                         s.scene_dirs.size() == 1 ? s.scene_dirs.front() : "one folder per seed");
        }
    });
}

}  // namespace utto::app

// utto ground: candidate goal poses for free-text queries on a labelled geometry-only map.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <memory>

#include "command_line.hpp"
#include "commands.hpp"
#include "utto/pipelines/ground.hpp"

namespace utto::app {

void RegisterGround(CLI::App& app, const GlobalOptions& global) {
    struct Options {
        pipelines::GroundConfig cfg;
        std::string start, standoff;
    };
    auto opt = std::make_shared<Options>();
    pipelines::GroundConfig& c = opt->cfg;
    ground::GroundOptions& g = c.options;
    opt->standoff = fmt::format("{}:{}", g.standoff_min, g.standoff_max);
    auto* cmd = app.add_subcommand(
        "ground", "Goal poses for open-vocabulary queries on a labelled map (docs/method.md §4)");
    cmd->add_option("--map", c.map,
                    "Labelled PLY (per-vertex label; `utto segment` labels.ply or a ground-truth "
                    "mesh), Z up")
        ->required();
    cmd->add_option(
           "--classes", c.classes,
           "The map's classes: scannet20|scannet40|scannet200|matterport21, a FILE, or \"a,b,...\"")
        ->capture_default_str();
    auto* query = cmd->add_option("--query", c.queries, "A free-text goal query (repeatable)");
    cmd->add_option("--goals", c.goals_file, "A file of queries, one per line")->excludes(query);
    cmd->add_option("--text-encoder", c.text_encoder,
                    "builtin, clip:MODEL.pt[,VOCAB] or table:T.npy[,NAMES]")
        ->capture_default_str();
    cmd->add_option("--templates", c.templates, "single|clip7|clip80|FILE (as `utto segment`)")
        ->capture_default_str();
    cmd->add_option("--start", opt->start,
                    "x,y of the robot (default: the first camera of the reconstruction behind the "
                    "map, else the "
                    "largest free region)");
    cmd->add_option("--robot-radius", g.robot_radius, "Free space is eroded by this (m)")
        ->capture_default_str();
    cmd->add_option("--robot-height", g.robot_height,
                    "Geometry up to this above the floor blocks (m)")
        ->capture_default_str();
    cmd->add_option("--standoff", opt->standoff,
                    "MIN:MAX distance of a goal from its component (m)")
        ->capture_default_str();
    cmd->add_option("--cell", g.cell, "Grid cell (m)")->capture_default_str();
    cmd->add_option("--min-confidence", g.min_confidence,
                    "Class vertices below this confidence are left out")
        ->capture_default_str();
    cmd->add_option("--min-component-area", g.min_component_area,
                    "Smaller components are dropped (m²)")
        ->capture_default_str();
    cmd->add_option("--min-similarity", c.min_similarity,
                    "A query whose best cosine is below this has no match")
        ->capture_default_str();
    cmd->add_option("--out", c.out_dir, "Output folder")->required();
    cmd->callback([opt, &global]() {
        pipelines::GroundConfig& cfg = opt->cfg;
        if (!opt->start.empty()) cfg.start = pipelines::ParseStart(opt->start);
        cfg.options.ParseStandoff(opt->standoff);
        cfg.threads = global.threads;
        cfg.command_line = CommandLine();
        const pipelines::GroundReport r = pipelines::RunGround(cfg);
        if (global.quiet) return;
        spdlog::info("start: {} ({})", r.start_source, r.start.reason);
        for (const auto& q : r.queries) {
            if (!q.match.matched) {
                spdlog::info("'{}': no match: {}", q.query, q.match.reason);
                continue;
            }
            int reachable = 0;
            for (const auto& cand : q.grounding.candidates) reachable += cand.reachable ? 1 : 0;
            spdlog::info("'{}' -> {} (cosine {:.3f}): {} candidate(s), {} reachable", q.query,
                         q.class_name, q.match.cosine, q.grounding.candidates.size(), reachable);
        }
        spdlog::info(
            "time: read {:.2f} s, text {:.2f} s, grid {:.2f} s, classes {:.2f} s, write {:.2f} s",
            r.read_s, r.text_s,
            r.timings.samples_s + r.timings.floor_s + r.timings.grid_s + r.timings.paths_s,
            r.timings.classes_s, r.write_s);
        spdlog::info("outputs: {}/goals.json, map.pgm, map.yaml, goals_top.png, run.json",
                     r.out_dir);
    });
}

}  // namespace utto::app

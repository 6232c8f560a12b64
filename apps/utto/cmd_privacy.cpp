// utto privacy: how much text and appearance an attacker recovers from each modality of a
// text-bearing SynthRooms scene (the paper's Table 2; docs/privacy.md).
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <memory>

#include "command_line.hpp"
#include "commands.hpp"
#include "utto/pipelines/privacy.hpp"

namespace utto::app {

void RegisterPrivacy(CLI::App& app, const GlobalOptions& global) {
    auto cfg = std::make_shared<pipelines::PrivacyConfig>();
    auto* cmd = app.add_subcommand(
        "privacy",
        "Privacy audit of a text-bearing scene (utto synth --text-items K [--audit-rgb]): OCR of "
        "every text item in each modality's crops (rgb, depth, mesh, phi, d2rgb), exact recovery, "
        "character similarity, a shuffled control, colour-attribute accuracy (Table 2)");
    cmd->add_option("--scene", cfg->scene_dir, "Scene folder written by utto synth")->required();
    cmd->add_option("--recon", cfg->recon_dir,
                    "utto reconstruct output of the scene's depth (mesh.ply, trajectory.txt): the "
                    "mesh and phi modalities render it (default: the reference mesh)");
    cmd->add_option("--segment", cfg->segment_dir,
                    "utto segment output of that mesh (labels.ply): its label map as a modality");
    cmd->add_option("--d2rgb", cfg->d2rgb_dir,
                    "Folder of images generated from the depth frames, N.png for frame N");
    cmd->add_option("--d2rgb-shuffled", cfg->d2rgb_shuffled_dir,
                    "The same images shuffled across frames (the control)");
    cmd->add_option("--engine", cfg->engine, "tesseract, ppocr or cmd:'PROGRAM {in} {out}'")
        ->capture_default_str();
    cmd->add_option("--engine-timeout", cfg->engine_timeout_s,
                    "cmd: time limit of one run; ppocr: of each image (s)")
        ->capture_default_str();
    cmd->add_option("--min-confidence", cfg->min_confidence,
                    "Keep OCR lines whose confidence is at least this (0..1)")
        ->capture_default_str();
    cmd->add_option("--attributes", cfg->attributes,
                    "Colour recogniser: builtin or cmd:'PROGRAM {in} {out}' (writes "
                    "{\"colour\": NAME})")
        ->capture_default_str();
    cmd->add_option("--views", cfg->views, "Frames per item: those that see its glyphs largest")
        ->capture_default_str();
    cmd->add_option("--crop-glyph-px", cfg->crop_glyph_px,
                    "Capital height in the rectified crops, pixels")
        ->capture_default_str();
    cmd->add_option("--out", cfg->out_dir, "Output folder")->required();
    cmd->callback([cfg, &global] {
        pipelines::PrivacyConfig c = *cfg;
        c.threads = global.threads;
        c.command_line = CommandLine();
        const pipelines::PrivacySummary s = pipelines::RunPrivacy(c);
        if (!global.quiet) {
            spdlog::info("privacy: {} of {} text items seen", s.seen_items, s.items);
            for (const auto& m : s.modalities)
                spdlog::info(
                    "  {:15s} exact {}/{}  char. similarity {:.1f}% (shuffled {:.1f}%)  "
                    "colour {:.1f}%",
                    m.name, m.exact, m.strings, 100.0 * m.char_similarity,
                    100.0 * m.char_similarity_shuffled, 100.0 * m.attribute_macro_accuracy);
            spdlog::info("outputs under {} (privacy.json, table.md, crops/)", s.out_dir);
        }
    });
}

void RegisterPrivacySweep(CLI::App& app, const GlobalOptions& global) {
    auto cfg = std::make_shared<pipelines::ReliefSweepConfig>();
    auto* cmd = app.add_subcommand(
        "privacy-sweep",
        "The relief sweep: where a depth camera starts to read embossed text, per glyph height, "
        "relief and distance (docs/privacy.md)");
    cmd->add_option("--glyphs-cm", cfg->glyphs_cm, "Capital heights, cm")
        ->delimiter(',')
        ->capture_default_str();
    cmd->add_option("--reliefs-mm", cfg->reliefs_mm, "Reliefs, mm")
        ->delimiter(',')
        ->capture_default_str();
    cmd->add_option("--distances-m", cfg->distances_m, "Viewing distances, m")
        ->delimiter(',')
        ->capture_default_str();
    cmd->add_option("--engine", cfg->engine, "tesseract, ppocr or cmd:'PROGRAM {in} {out}'")
        ->capture_default_str();
    cmd->add_option("--min-confidence", cfg->min_confidence,
                    "Keep OCR lines whose confidence is at least this (0..1)")
        ->capture_default_str();
    cmd->add_option("--seed", cfg->seed, "Seed of the strings and the sensor noise")
        ->capture_default_str();
    cmd->add_option("--out", cfg->out_dir, "Output folder")->required();
    cmd->callback([cfg, &global] {
        pipelines::ReliefSweepConfig c = *cfg;
        c.command_line = CommandLine();
        const pipelines::ReliefSweepSummary s = pipelines::RunReliefSweep(c);
        if (!global.quiet) {
            spdlog::info("privacy-sweep: {} cells; smallest relief read at 1 m: {}", s.cells.size(),
                         s.smallest_relief_at_1m_mm < 0
                             ? std::string("none")
                             : fmt::format("{} mm", s.smallest_relief_at_1m_mm));
            spdlog::info("outputs under {} (table.md, sweep.json, sweep_1m.png)", c.out_dir);
        }
    });
}

}  // namespace utto::app

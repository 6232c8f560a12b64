// `utto fuse2d`: a 2D model's per-pixel features or labels along a depth sequence, fused onto a
// depth-only map (docs/fusion.md).
#include <spdlog/spdlog.h>

#include "commands.hpp"
#include "depth_flags.hpp"
#include "refine_flags.hpp"
#include "utto/core/error.hpp"
#include "utto/pipelines/fuse2d.hpp"

namespace utto::app {
namespace {

struct Fuse2dOptions {
    pipelines::Fuse2dConfig config;
    std::string format = "auto";
    std::string intrinsics;
    double depth_scale = 0;
    std::string resolution;
    std::string reliability = ToString(core::RefineOptions{}.tta.reliability);
    std::string geo_graph = "knn";
};

/// "WxH" -> width, height; throws ConfigError naming the flag otherwise.
void ParseResolution(const std::string& text, pipelines::FusionOptions* o) {
    const auto x = text.find('x');
    try {
        if (x == std::string::npos) throw std::invalid_argument("no x");
        size_t used_w = 0, used_h = 0;
        o->width = std::stoi(text.substr(0, x), &used_w);
        o->height = std::stoi(text.substr(x + 1), &used_h);
        if (used_w != x || used_h != text.size() - x - 1) throw std::invalid_argument("trailing");
    } catch (const std::exception&) {
        throw core::ConfigError("--resolution = " + text + ": expected WxH, e.g. 320x240");
    }
    if (o->width <= 0 || o->height <= 0)
        throw core::ConfigError("--resolution = " + text + ": both sizes must be > 0");
}

}  // namespace

void RegisterFuse2d(CLI::App& app, const GlobalOptions& global) {
    auto opt = std::make_shared<Fuse2dOptions>();
    auto& c = opt->config;
    CLI::App* cmd = app.add_subcommand(
        "fuse2d",
        "Fuse a 2D model's per-pixel features or labels along a depth sequence onto a map");
    cmd->add_option("--scene", c.scene, "Scene PLY (mesh or point cloud) whose vertices are fused")
        ->required();
    cmd->add_option("--frames", c.frames,
                    "Depth sequence with poses, in any layout `utto reconstruct` reads")
        ->required();
    cmd->add_option("--format", opt->format,
                    "auto|tum|sens|scannet|synthrooms|7scenes|redwood|replica")
        ->capture_default_str();
    cmd->add_option("--intrinsics", opt->intrinsics, "fx,fy,cx,cy (overrides the format's)");
    cmd->add_option("--depth-scale", opt->depth_scale,
                    "raw depth / scale = metres (overrides the format's)");
    cmd->add_option("--trajectory", c.trajectory,
                    "Camera-to-scene poses, TUM format (a reconstruction's trajectory.txt); "
                    "default: the dataset's poses");
    auto* features = cmd->add_option("--pixel-features", c.pixel_features,
                                     "Per-frame H x W x d float32 .npy in the text encoder's "
                                     "space, a pattern with {n} = frame index ('P/{n}.npy')");
    auto* labels = cmd->add_option("--pixel-labels", c.pixel_labels,
                                   "Per-frame 16-bit PNG of class indices into --classes "
                                   "(65535 = none), a pattern with {n} ('P/{n}.png')");
    features->excludes(labels);
    cmd->add_option(
           "--classes", c.classes,
           "scannet20|scannet40|scannet200|matterport21, a class-list FILE, or \"sofa,chair,...\"")
        ->capture_default_str();
    cmd->add_option("--text-encoder", c.text_encoder,
                    "With --pixel-features: builtin, clip:MODEL.pt[,VOCAB] or table:T.npy[,NAMES]")
        ->capture_default_str();
    cmd->add_option("--templates", c.templates, "single|clip7|clip80|FILE")->capture_default_str();
    cmd->add_option("--depth-tolerance", c.fusion.depth_tolerance,
                    "A vertex is kept when |z - depth| <= this x depth")
        ->capture_default_str();
    cmd->add_option("--border", c.fusion.border, "Pixels of the 2D input ignored along each side")
        ->capture_default_str();
    cmd->add_option("--resolution", opt->resolution,
                    "WxH of the 2D inputs (default: the first frame's file)");
    cmd->add_option("--every", c.every, "Fuse every K-th frame")->capture_default_str();
    cmd->add_option("--sample-inside", c.sample_inside,
                    "Sample a mesh vertex this share of the way to its faces' centroid (0: at the "
                    "vertex, as OpenScene)")
        ->capture_default_str();
    cmd->add_flag("--utto", c.utto,
                  "Refine the fused result with UTTO (the frames as its views; no E_sem)");
    cmd->add_option("--out", c.out_dir, "Output folder")->required();
    AddRefineOptions(cmd, c.refine, &opt->reliability, &opt->geo_graph);
    cmd->callback([opt, &global]() {
        auto& cfg = opt->config;
        cfg.format = recon::io::ParseDepthFormat(opt->format);
        if (!opt->intrinsics.empty()) cfg.overrides.intrinsics = ParseIntrinsics(opt->intrinsics);
        if (opt->depth_scale != 0) {
            if (!(opt->depth_scale > 0)) throw core::ConfigError("--depth-scale must be > 0");
            cfg.overrides.depth_scale = opt->depth_scale;
        }
        if (!opt->resolution.empty()) ParseResolution(opt->resolution, &cfg.fusion);
        PrepareRefineRun(cfg, opt->reliability, opt->geo_graph, global);
        const pipelines::Fuse2dReport r = pipelines::RunFuse2d(cfg);
        if (global.quiet) return;
        spdlog::info("{} vertices, {} frames fused ({} without a pose skipped)", r.vertices,
                     r.frames_used, r.frames_without_pose);
        spdlog::info("{:.1f}% of the vertices unseen (label -1); {:.2f} frames per vertex",
                     100.0 * r.unseen_fraction, r.mean_views);
        spdlog::info("time: read {:.2f} s, fuse {:.2f} s, refine {:.2f} s, write {:.2f} s",
                     r.read_s, r.fuse_s, r.refine_s, r.write_s);
        spdlog::info(
            "outputs: {}/labels.ply, views.npy, labels_palette.ply, labels_top.png, "
            "run.json (probs.npy, unary.npy with features or --utto)",
            r.out_dir);
    });
}

}  // namespace utto::app

#include "utto/pipelines/synth.hpp"

#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include <atomic>
#include <filesystem>

#include "utto/core/error.hpp"
#include "utto/core/stopwatch.hpp"
#include "utto/io/atomic_file.hpp"
#include "utto/io/ply.hpp"
#include "utto/io/provenance.hpp"
#include "utto/pipelines/threading.hpp"
#include "utto/render/depth_renderer.hpp"
#include "utto/synth/audit_rgb.hpp"
#include "utto/synth/depth_png.hpp"
#include "utto/synth/observable_surface.hpp"
#include "utto/synth/scanned_surface.hpp"
#include "utto/synth/scannet_export.hpp"

namespace utto::pipelines {

void SynthConfig::Validate() const {
    if (out_dir.empty())
        throw core::ConfigError("synth.out_dir = '': an output folder is required");
    if (count < 1 || count > 100000)
        throw core::ConfigError("synth.count = " + std::to_string(count) +
                                ": must be in [1, 100000]");
    if (threads < 0)
        throw core::ConfigError("synth.threads = " + std::to_string(threads) + ": must be >= 0");
    room.Validate();
    trajectory.Validate();
    camera.Validate();
    noise.Validate();
}

const char* SynthSplit(uint64_t seed) {
    if (seed <= kSynthValidationLast) return "validation";
    if (seed >= kSynthTrainFirst && seed <= kSynthTrainLast) return "train";
    return "other";
}

std::string SynthSummary::BriefReport() const {
    return fmt::format(
        "synth: {} scene(s), {} depth frames in {:.1f} s ({:.1f} frames/s), {:.1f}% valid pixels",
        scenes, frames, seconds, seconds > 0 ? static_cast<double>(frames) / seconds : 0.0,
        100.0 * valid_pixel_fraction);
}

namespace {

// One scene into the folder `name` of `out`; returns the number of valid pixels.
int64_t WriteScene(const SynthConfig& cfg, uint64_t seed, const io::StagedOutputDir& out,
                   const std::string& name) {
    const std::string dir = out.Folder(name);
    synth::RoomOptions ro = cfg.room;
    ro.seed = seed;
    const synth::Room room = synth::GenerateRoom(ro);
    const synth::Trajectory traj = synth::MakeTrajectory(room, cfg.trajectory, seed);
    const render::DepthRenderer renderer(room.mesh);
    (void)out.Folder(name + "/depth");
    (void)out.Folder(name + "/pose");
    (void)out.Folder(name + "/intrinsic");
    if (cfg.audit_rgb) (void)out.Folder(name + "/audit_rgb");
    io::WriteTextAtomic(dir + "/intrinsic/intrinsic_depth.txt", synth::FormatIntrinsic(cfg.camera));
    io::PlyWriteOptions ply;
    io::WritePly(dir + "/" + name + "_gt.ply", room.mesh, ply);
    // The part of the reference any camera in the room can see (completeness is scored on it).
    io::WritePly(dir + "/" + name + "_observable.ply", synth::ObservableSurface(room), ply);
    // The part this scan saw (the reference for the completeness of a reconstruction of it).
    synth::ScannedOptions scanned;
    scanned.min_depth_m = cfg.noise.min_depth_m;
    scanned.max_depth_m = cfg.noise.max_depth_m;
    scanned.max_incidence_deg = cfg.noise.grazing_end_deg;
    io::WritePly(dir + "/" + name + "_scanned.ply",
                 synth::ScannedSurface(room.mesh, traj.poses, cfg.camera, scanned), ply);
    nlohmann::json scene = synth::SceneDescription(room, traj, cfg.camera, cfg.noise);
    if (cfg.audit_rgb) {
        const render::PinholeIntrinsics k = synth::AuditRgbIntrinsics(cfg.camera);
        scene["audit_rgb"] = {{"folder", "audit_rgb"},
                              {"width", k.width},
                              {"height", k.height},
                              {"fx", k.fx},
                              {"fy", k.fy},
                              {"cx", k.cx},
                              {"cy", k.cy},
                              {"pose", "the depth frame's (pose/N.txt)"},
                              {"use", "the privacy audit only; no other command reads them"}};
    }
    io::WriteJson(dir + "/scene.json", scene);
    std::atomic<int64_t> valid{0};
    const std::vector<synth::Material> materials = synth::InstanceMaterials(room);
    tbb::parallel_for(size_t{0}, traj.poses.size(), [&](size_t f) {
        const render::DepthFrame ideal = renderer.Render(traj.poses[f], cfg.camera);
        const std::vector<float> depth =
            synth::ApplySensorNoise(ideal, cfg.noise, seed, f, &materials);
        const synth::DepthImage16 img = synth::QuantiseDepth(depth, ideal.width, ideal.height);
        int64_t n = 0;
        for (uint16_t p : img.pixels) n += p != 0 ? 1 : 0;
        valid += n;
        synth::WriteDepthPng(dir + "/depth/" + std::to_string(f) + ".png", img);
        io::WriteTextAtomic(dir + "/pose/" + std::to_string(f) + ".txt",
                            synth::FormatPose(traj.poses[f]));
        if (cfg.audit_rgb)
            render::WriteRgbPng(dir + "/audit_rgb/" + std::to_string(f) + ".png",
                                synth::RenderAuditRgb(room, renderer, traj.poses[f],
                                                      synth::AuditRgbIntrinsics(cfg.camera)));
    });
    return valid.load();
}

}  // namespace

SynthSummary RunSynth(const SynthConfig& cfg, const std::function<void(int, int)>& progress) {
    cfg.Validate();
    const core::Stopwatch clock;
    SynthSummary summary;
    io::StagedOutputDir out(cfg.out_dir);
    int64_t valid = 0;
    RunInArena(cfg.threads, [&] {
        for (int i = 0; i < cfg.count; ++i) {
            const uint64_t seed = cfg.first_seed + static_cast<uint64_t>(i);
            const std::string name = synth::SceneName(seed);
            valid += WriteScene(cfg, seed, out, name);
            summary.scene_dirs.push_back(out.FinalPath(name));
            summary.frames += cfg.trajectory.frames;
            ++summary.scenes;
            if (progress) progress(i + 1, cfg.count);
        }
    });
    summary.seconds = clock.Seconds();
    summary.valid_pixel_fraction =
        static_cast<double>(valid) /
        (static_cast<double>(summary.frames) * cfg.camera.width * cfg.camera.height);
    nlohmann::json record =
        io::RunRecordHeader(cfg.command_line.empty() ? "utto synth" : cfg.command_line, false);
    record["streams_read"] = nlohmann::json::array();
    record["inputs"] = nlohmann::json::array();
    record["parameters"] = {
        {"first_seed", cfg.first_seed},
        {"count", cfg.count},
        {"frames", cfg.trajectory.frames},
        {"width", cfg.camera.width},
        {"height", cfg.camera.height},
        {"noise", cfg.noise.enabled},
        {"split", SynthSplit(cfg.first_seed)},
        {"view_knots", cfg.trajectory.knots_per_second},
        {"view_yaw", cfg.trajectory.view_yaw == synth::ViewYaw::kWorld ? "world" : "heading"},
        {"max_frame_skip", cfg.trajectory.max_frame_skip},
        {"walk", synth::WalkShapeName(cfg.trajectory.walk)},
        {"max_edge_m", cfg.room.max_edge_m}};
    if (cfg.room.text_items > 0) {
        record["parameters"]["text_items"] = cfg.room.text_items;
        record["parameters"]["text_relief_mm"] = cfg.room.text_relief_mm;
    }
    if (cfg.audit_rgb) record["parameters"]["audit_rgb"] = true;
    nlohmann::json scenes = nlohmann::json::array();
    for (int i = 0; i < cfg.count; ++i)
        scenes.push_back(synth::SceneName(cfg.first_seed + static_cast<uint64_t>(i)));
    record["scenes"] = scenes;
    record["summary"] = {{"frames", summary.frames},
                         {"seconds", summary.seconds},
                         {"valid_pixel_fraction", summary.valid_pixel_fraction}};
    io::WriteJson(out.Path("synth_run.json"), record);
    out.Commit();
    return summary;
}

}  // namespace utto::pipelines

// 2D-to-3D fusion (`utto fuse2d`): 300 frames of a SynthRooms scan (640x480 depth PNGs, dataset
// poses) and 320x240 label maps onto a >= 500k-vertex mesh of the same room, end to end through
// the files (target: under 10 s on 2 cores), and one frame's projection alone.
// Run: build/bench/bench_fuse2d --benchmark_out=bench/results/fuse2d.json
// --benchmark_out_format=json
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <filesystem>
#include <fstream>

#include "../tests/support/label_maps.hpp"
#include "bench_context.hpp"
#include "utto/core/stopwatch.hpp"
#include "utto/io/ply.hpp"
#include "utto/pipelines/fuse2d.hpp"
#include "utto/pipelines/segment.hpp"
#include "utto/pipelines/synth.hpp"
#include "utto/pipelines/threading.hpp"
#include "utto/recon/io/ground_truth.hpp"

namespace {
namespace fs = std::filesystem;
using namespace utto;

constexpr int kFrames = 300;
constexpr int kMapW = 320, kMapH = 240;

struct Inputs {
    fs::path root, scene_dir, mesh, maps;
    int64_t vertices = 0;
    double setup_s = 0.0;
};

/// The scan, the fine mesh and the label maps, made once per process in a temporary folder.
const Inputs& TheInputs() {
    static const Inputs in = [] {
        core::Stopwatch clock;
        Inputs r;
        r.root = fs::temp_directory_path() / ("utto_bench_fuse2d_" + std::to_string(::getpid()));
        fs::remove_all(r.root);
        pipelines::SynthConfig sc;
        sc.out_dir = (r.root / "data").string();
        sc.first_seed = 7;
        sc.trajectory.frames = kFrames;
        pipelines::RunSynth(sc);
        r.scene_dir = r.root / "data" / "synth_000007";
        // The same room meshed finely enough for >= 500k vertices (the layout does not depend on
        // the spacing).
        synth::RoomOptions o;
        o.seed = 7;
        synth::Room room;
        for (o.max_edge_m = 0.05;; o.max_edge_m *= 0.9) {
            room = synth::GenerateRoom(o);
            if (room.mesh.NumVertices() >= 500000) break;
        }
        r.vertices = room.mesh.NumVertices();
        core::Scene geometry;
        geometry.positions = room.mesh.positions;
        geometry.faces = room.mesh.faces;
        r.mesh = r.root / "mesh.ply";
        io::WritePly(r.mesh.string(), geometry);
        // Label maps of the room's ground truth along the scan (scannet40 class indices).
        r.maps = r.root / "maps";
        const recon::io::DepthSequence seq(r.scene_dir.string(), recon::io::DepthFormat::kAuto, {});
        std::vector<Eigen::Matrix4d> poses;
        for (const auto& p : recon::io::ReadGroundTruth(seq)) poses.push_back(p.value());
        utto::testing::WriteLabelMaps(room.mesh, poses, seq.intrinsics(), kMapW, kMapH,
                                      pipelines::ResolveSegmentClasses("scannet40"), r.maps);
        r.setup_s = clock.Seconds();
        return r;
    }();
    return in;
}

void BM_Fuse2d(benchmark::State& state) {
    const Inputs& in = TheInputs();
    pipelines::Fuse2dConfig cfg;
    cfg.scene = in.mesh.string();
    cfg.frames = in.scene_dir.string();
    cfg.pixel_labels = (in.maps / "{n}.png").string();
    cfg.classes = "scannet40";
    cfg.out_dir = (in.root / "out").string();
    cfg.threads = static_cast<int>(state.range(0));
    pipelines::Fuse2dReport r;
    for (auto _ : state) {
        fs::remove_all(cfg.out_dir);
        r = pipelines::RunFuse2d(cfg);
    }
    state.counters["vertices"] = static_cast<double>(r.vertices);
    state.counters["frames"] = static_cast<double>(r.frames_used);
    state.counters["read_s"] = r.read_s;
    state.counters["fuse_s"] = r.fuse_s;
    state.counters["write_s"] = r.write_s;
    state.counters["unseen_fraction"] = r.unseen_fraction;
    state.counters["mean_views"] = r.mean_views;
}
BENCHMARK(BM_Fuse2d)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1)
    ->Repetitions(3);

/// One frame: projection and depth test of every vertex (the part that grows with V x frames).
void BM_FramePixels(benchmark::State& state) {
    const Inputs& in = TheInputs();
    const core::Scene mesh = io::ReadPly(in.mesh.string());
    const recon::io::DepthSequence seq(in.scene_dir.string(), recon::io::DepthFormat::kAuto, {});
    const auto poses = recon::io::ReadGroundTruth(seq);
    const recon::DepthImage depth = seq.LoadDepth(100);
    pipelines::FusionOptions o;
    o.width = kMapW;
    o.height = kMapH;
    std::vector<int32_t> pixel;
    pipelines::RunInArena(static_cast<int>(state.range(0)), [&] {
        for (auto _ : state) {
            pipelines::FramePixels(mesh.positions, poses[100].value(), depth, seq.intrinsics(), o,
                                   &pixel);
            benchmark::DoNotOptimize(pixel.data());
        }
    });
    state.counters["vertices"] = static_cast<double>(mesh.NumVertices());
    state.counters["kept"] = static_cast<double>(
        std::count_if(pixel.begin(), pixel.end(), [](int32_t p) { return p >= 0; }));
}
BENCHMARK(BM_FramePixels)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Repetitions(3);

}  // namespace

int main(int argc, char** argv) {
    utto::app::ConfigureHeap();
    utto::bench::DescribeMachine();
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    benchmark::AddCustomContext("scene",
                                "SynthRooms seed 7 (generator 2), 300 frames at 640x480, "
                                "its room meshed to >= 500k vertices; 320x240 label maps "
                                "of its ground truth, scannet40");
    std::ifstream load("/proc/loadavg");
    std::string loadavg;
    std::getline(load, loadavg);
    benchmark::AddCustomContext("loadavg_at_start", loadavg);
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    fs::remove_all(fs::temp_directory_path() / ("utto_bench_fuse2d_" + std::to_string(::getpid())));
    return 0;
}

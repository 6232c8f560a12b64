// Tracking + integration throughput of utto's depth-only reconstruction on real TUM fr1/xyz depth
// (37 frames played forwards and backwards so the motion stays continuous), at 640x480 and at
// 320x240, the time per stage of a 300-frame sequence, and the whole `utto reconstruct` pipeline
// (tracking, fragments, loop closures, pose graph, re-integration, meshing, gravity frame) on a
// 1000-frame closed SynthRooms walk at 640x480, read from its files as the command reads them
// (BENCH_LONG_SEED picks the seed, default 0; BENCH_LONG_FRAMES the length). Run:
//   build/bench/bench_recon --benchmark_out=bench/results/recon.json --benchmark_out_format=json
#include <benchmark/benchmark.h>
#include <tbb/task_arena.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "../tests/common/data_dir.hpp"
#include "utto/core/stopwatch.hpp"
#include "utto/pipelines/reconstruct.hpp"
#include "utto/pipelines/synth.hpp"
#include "utto/recon/dense_tracker.hpp"
#include "utto/recon/io/depth_sequence.hpp"
#include "utto/recon/mesh_extraction.hpp"

using namespace utto::recon;

namespace {

constexpr int kThreads = 2;

struct Sequence {
    Intrinsics k;
    std::vector<DepthImage> frames;
};

const Sequence& Tum(int level) {
    static Sequence seq[2];
    if (seq[level].frames.empty()) {
        io::DepthSequence s(utto::testing::DataDir() + "/tum_fr1_xyz", io::DepthFormat::kTum, {});
        seq[level].k = s.intrinsics().Downsampled(level);
        for (size_t i = 0; i < s.NumFrames(); ++i) {
            DepthImage d = s.LoadDepth(i);
            if (level == 1) d = DownsampleDepth(d);
            seq[level].frames.push_back(std::move(d));
        }
    }
    return seq[level];
}

/// Frame i of the ping-pong playback 0, 1, ..., n-1, n-2, ..., 1, 0, 1, ...
size_t PingPong(size_t i, size_t n) {
    const size_t period = 2 * (n - 1), j = i % period;
    return j < n ? j : period - j;
}

std::string LoadAverage() {
    std::ifstream in("/proc/loadavg");
    std::string a, b, c;
    in >> a >> b >> c;
    return a + " " + b + " " + c;
}

void BM_TrackIntegrate(benchmark::State& state) {
    const Sequence& seq = Tum(static_cast<int>(state.range(0)));
    tbb::task_arena arena(kThreads);
    TrackerConfig cfg;
    DenseTracker tracker(cfg, seq.k);
    size_t i = 0, dropped = 0;
    double track = 0, integrate = 0, raycast = 0;
    for (auto _ : state) {
        FrameResult r;
        arena.execute([&] { r = tracker.Process(seq.frames[PingPong(i++, seq.frames.size())]); });
        dropped += r.integrated ? 0 : 1;
        track += r.seconds_track;
        integrate += r.seconds_integrate;
        raycast += r.seconds_raycast;
    }
    state.SetItemsProcessed(state.iterations());
    const double n = static_cast<double>(state.iterations());
    state.counters["fps"] = benchmark::Counter(n, benchmark::Counter::kIsRate);
    state.counters["dropped"] = static_cast<double>(dropped);
    state.counters["ms_track"] = 1e3 * track / n;
    state.counters["ms_integrate"] = 1e3 * integrate / n;
    state.counters["ms_raycast"] = 1e3 * raycast / n;
    state.counters["width"] = seq.k.width;
    state.SetLabel("TUM fr1/xyz ping-pong, " + std::to_string(seq.k.width) + "x" +
                   std::to_string(seq.k.height) + ", load " + LoadAverage());
}
BENCHMARK(BM_TrackIntegrate)
    ->Arg(0)
    ->Arg(1)
    ->Iterations(150)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime();

void BM_Sequence300Stages(benchmark::State& state) {
    const Sequence& seq = Tum(0);
    tbb::task_arena arena(kThreads);
    for (auto _ : state) {
        TrackerConfig cfg;
        DenseTracker tracker(cfg, seq.k);
        double track = 0, integrate = 0, raycast = 0, mesh = 0;
        arena.execute([&] {
            for (size_t i = 0; i < 300; ++i) {
                const FrameResult r = tracker.Process(seq.frames[PingPong(i, seq.frames.size())]);
                track += r.seconds_track;
                integrate += r.seconds_integrate;
                raycast += r.seconds_raycast;
            }
            const utto::core::Stopwatch watch;
            MeshSummary ms;
            benchmark::DoNotOptimize(ExtractMesh(tracker.volume(), MeshCleanupConfig{}, ms));
            mesh = watch.Seconds();
        });
        state.counters["s_track"] = track;
        state.counters["s_integrate"] = integrate;
        state.counters["s_raycast"] = raycast;
        state.counters["s_mesh"] = mesh;
        state.counters["fps_track_integrate"] = 300.0 / (track + integrate + raycast);
        state.counters["blocks"] = static_cast<double>(tracker.volume().NumBlocks());
    }
    state.SetLabel("300 frames 640x480, voxel 1 cm, load " + LoadAverage());
}
BENCHMARK(BM_Sequence300Stages)
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime();

int EnvInt(const char* name, int fallback) {
    const char* v = std::getenv(name);
    return v != nullptr ? std::atoi(v) : fallback;
}

namespace fs = std::filesystem;

/// The long scan, written once per process to a temporary folder removed at exit.
struct LongScan {
    fs::path dir;
    utto::pipelines::SynthConfig config;
    std::string scene;
    LongScan()
        : dir(fs::temp_directory_path() / ("utto_bench_long_" + std::to_string(::getpid()))) {
        config.out_dir = (dir / "scans").string();
        config.first_seed = static_cast<uint64_t>(EnvInt("BENCH_LONG_SEED", 0));
        config.trajectory.frames = EnvInt("BENCH_LONG_FRAMES", 1000);
        config.threads = kThreads;
        scene = utto::pipelines::RunSynth(config).scene_dirs.at(0);
    }
    ~LongScan() { fs::remove_all(dir); }
    LongScan(const LongScan&) = delete;
    LongScan& operator=(const LongScan&) = delete;
};

void BM_LongScanPipeline(benchmark::State& state) {
    static const LongScan scan;
    const utto::pipelines::SynthConfig& sc = scan.config;
    const fs::path& dir = scan.dir;
    utto::pipelines::ReconstructConfig rc;
    rc.input = scan.scene;
    rc.out = (dir / "out").string();
    rc.evaluate_ground_truth = true;
    tbb::task_arena arena(kThreads);
    utto::pipelines::ReconstructSummary summary;
    for (auto _ : state) {
        fs::remove_all(rc.out);
        const utto::core::Stopwatch watch;
        arena.execute([&] { summary = utto::pipelines::RunReconstruct(rc); });
        state.SetIterationTime(watch.Seconds());
    }
    std::ifstream in(rc.out + "/run.json");
    const nlohmann::json run = nlohmann::json::parse(in);
    for (const auto& [stage, seconds] : run["seconds"].items())
        if (seconds.is_number()) state.counters["s_" + stage] = seconds.get<double>();
    for (const auto& [stage, seconds] : run["pose_graph"]["seconds"].items())
        state.counters["s_pose_graph_" + stage] = seconds.get<double>();
    const double frames = static_cast<double>(summary.frames);
    state.counters["frames"] = frames;
    state.counters["fps_end_to_end"] = frames / run["seconds"]["total"].get<double>();
    state.counters["fps_track_integrate"] = summary.fps_track_integrate;
    state.counters["ate_cm"] = 100.0 * summary.ate_rmse;
    state.counters["loop_pairs_tested"] = run["pose_graph"]["loop_pairs_tested"].get<double>();
    state.counters["loop_edges_kept"] = run["pose_graph"]["loop_edges_kept"].get<double>();
    state.SetLabel("SynthRooms seed " + std::to_string(sc.first_seed) + ", " +
                   std::to_string(sc.trajectory.frames) + " frames 640x480 closed walk, load " +
                   LoadAverage());
}
BENCHMARK(BM_LongScanPipeline)
    ->UseManualTime()
    ->Iterations(1)
    ->Repetitions(3)
    ->Unit(benchmark::kSecond)
    ->MeasureProcessCPUTime();

}  // namespace

int main(int argc, char** argv) {
    benchmark::Initialize(&argc, argv);
    benchmark::AddCustomContext(
        "machine", "Debian 12 VM, " + std::to_string(std::thread::hardware_concurrency()) +
                       " hardware threads shared with other jobs; utto uses " +
                       std::to_string(kThreads) + " TBB threads");
    benchmark::AddCustomContext("load_average_at_start", LoadAverage());
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}

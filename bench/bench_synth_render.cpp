// Depth rendering throughput of utto_synth: Embree ray casting of a generated room at ScanNet's
// 640x480, the structured-light noise model and the 16-bit PNG encoding, per frame.
// Run: build/bench/bench_synth_render --benchmark_out=bench/results/synth_render.json
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>
#include <tbb/info.h>

#include <fstream>
#include <thread>

#include "utto/render/depth_renderer.hpp"
#include "utto/synth/depth_png.hpp"
#include "utto/synth/room.hpp"
#include "utto/synth/sensor_noise.hpp"
#include "utto/synth/trajectory.hpp"

namespace {

using namespace utto::synth;

struct Fixture {
    Room room;
    Trajectory trajectory;
    std::unique_ptr<utto::render::DepthRenderer> renderer;
    Fixture() {
        RoomOptions ro;
        ro.seed = 7;
        ro.generator = 1;  // the rooms the recorded results were measured on
        room = GenerateRoom(ro);
        TrajectoryOptions to;
        to.frames = 300;
        trajectory = MakeTrajectory(room, to, 7);
        renderer = std::make_unique<utto::render::DepthRenderer>(room.mesh);
    }
};

Fixture& Scene7() {
    static Fixture f;
    return f;
}

void BM_RenderFrame(benchmark::State& state) {
    const int threads = static_cast<int>(state.range(0));
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism,
                              static_cast<size_t>(threads));
    Fixture& f = Scene7();
    const utto::render::PinholeIntrinsics k;
    size_t i = 0;
    for (auto _ : state) {
        const utto::render::DepthFrame frame =
            f.renderer->Render(f.trajectory.poses[i++ % f.trajectory.poses.size()], k);
        benchmark::DoNotOptimize(frame.depth.data());
    }
    state.counters["frames_per_s"] =
        benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
    state.counters["Mrays_per_s"] =
        benchmark::Counter(static_cast<double>(state.iterations()) * k.width * k.height / 1e6,
                           benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RenderFrame)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_SensorNoise(benchmark::State& state) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    Fixture& f = Scene7();
    const utto::render::DepthFrame frame =
        f.renderer->Render(f.trajectory.poses[0], utto::render::PinholeIntrinsics{});
    const SensorNoise noise;
    uint64_t n = 0;
    for (auto _ : state) benchmark::DoNotOptimize(ApplySensorNoise(frame, noise, 7, n++).data());
    state.counters["frames_per_s"] =
        benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SensorNoise)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_PngWrite(benchmark::State& state) {
    Fixture& f = Scene7();
    const utto::render::DepthFrame frame =
        f.renderer->Render(f.trajectory.poses[0], utto::render::PinholeIntrinsics{});
    const DepthImage16 img =
        QuantiseDepth(ApplySensorNoise(frame, SensorNoise{}, 7, 0), frame.width, frame.height);
    const std::string path = "/tmp/utto_bench_synth_depth.png";
    for (auto _ : state) WriteDepthPng(path, img);
    std::ifstream in(path, std::ios::binary | std::ios::ate);
    state.counters["bytes"] = static_cast<double>(in.tellg());
    state.counters["frames_per_s"] =
        benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_PngWrite)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_GenerateRoom(benchmark::State& state) {
    uint64_t seed = 0;
    for (auto _ : state) {
        RoomOptions ro;
        ro.seed = seed++;
        ro.generator = 1;  // the rooms the recorded results were measured on
        benchmark::DoNotOptimize(GenerateRoom(ro).mesh.positions.data());
    }
}
BENCHMARK(BM_GenerateRoom)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
    benchmark::Initialize(&argc, argv);
    Fixture& f = Scene7();
    benchmark::AddCustomContext(
        "machine", "Debian 12 container, " + std::to_string(std::thread::hardware_concurrency()) +
                       " hardware threads shared with other jobs (load varies)");
    benchmark::AddCustomContext("scene", "synth seed 7 (" + std::string(RoomTypeName(f.room.type)) +
                                             "), " + std::to_string(f.room.mesh.faces.rows()) +
                                             " triangles, 640x480, fx 577.6");
    std::ifstream load("/proc/loadavg");
    std::string loadavg;
    std::getline(load, loadavg);
    benchmark::AddCustomContext("loadavg_at_start", loadavg);
    benchmark::AddCustomContext(
        "note",
        "real_time is wall clock on a shared machine; cpu_time is the calling thread's CPU");
    benchmark::AddCustomContext("embree",
                                "libembree-dev 3.13 (Debian), robust scene flag, coherent "
                                "rtcIntersect8 packets (4x2 pixels)");
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}

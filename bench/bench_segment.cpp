// `utto segment` end to end with the built-in models on a ~150k-vertex SynthRooms mesh (issue:
// under 10 s on 2 cores, with its time per stage): read, text prototypes, backbone on the M = 8
// TTA views, phi (R = 12 renderings), refinement (TTA aggregation, prototypes, graphs, solve) and
// writing every output. The scene's labels are not read.
// Run: build/bench/bench_segment --benchmark_out=bench/results/segment.json
// --benchmark_out_format=json
#include <benchmark/benchmark.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "bench_context.hpp"
#include "bench_scenes.hpp"
#include "utto/io/ply.hpp"
#include "utto/pipelines/segment.hpp"

namespace {

using namespace utto;
namespace fs = std::filesystem;

/// bench::Room150k()'s geometry (no labels), written once as a PLY.
const std::string& ScenePath() {
    static const std::string path = [] {
        const fs::path dir = fs::temp_directory_path() / "utto_bench_segment";
        fs::create_directories(dir);
        const std::string p = (dir / "room7_150k.ply").string();
        io::WritePly(p, bench::Room150kGeometry());
        return p;
    }();
    return path;
}

void BM_Segment(benchmark::State& state) {
    pipelines::SegmentConfig cfg;
    cfg.scene = ScenePath();
    cfg.out_dir = (fs::temp_directory_path() / "utto_bench_segment" / "out").string();
    cfg.threads = static_cast<int>(state.range(0));
    pipelines::SegmentReport r;
    for (auto _ : state) {
        fs::remove_all(cfg.out_dir);
        r = pipelines::RunSegment(cfg);
    }
    state.counters["vertices"] = static_cast<double>(r.vertices);
    state.counters["views"] = r.views;
    state.counters["read_s"] = r.read_s;
    state.counters["text_s"] = r.text_s;
    state.counters["backbone_s"] = r.backbone_s;
    state.counters["phi_s"] = r.phi_s;
    state.counters["refine_s"] = r.refine_s;
    state.counters["refine_tta_s"] = r.timings.tta_s;
    state.counters["refine_prototypes_s"] = r.timings.prototypes_s;
    state.counters["refine_graphs_s"] = r.timings.graphs_s;
    state.counters["refine_solve_s"] = r.timings.solve_s;
    state.counters["write_s"] = r.write_s;
    state.counters["cg_iterations"] = r.solve.iterations;
}
BENCHMARK(BM_Segment)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1)
    ->Repetitions(3);

}  // namespace

int main(int argc, char** argv) {
    utto::app::ConfigureHeap();
    utto::bench::DescribeMachine();
    benchmark::Initialize(&argc, argv);
    benchmark::AddCustomContext(
        "scene", "synth seed 7 geometry, max_edge_m tuned to >= 150k vertices, " + ScenePath());
    benchmark::AddCustomContext(
        "models",
        "built-in backbone, WordNet text encoder, image encoder; scannet20; M = 8, R = 12");
    std::ifstream load("/proc/loadavg");
    std::string loadavg;
    std::getline(load, loadavg);
    benchmark::AddCustomContext("loadavg_at_start", loadavg);
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}

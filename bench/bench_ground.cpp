// Semantic goal grounding on a 500k-vertex labelled map (target: under 1 s on 2 cores), by stage.
// The map is SynthRooms validation room 7 subdivided to about 500k vertices (labels from the
// room, confidences drawn per vertex). BM_Grounder: the computation for four queries (samples,
// floor, grid, start and paths, class components and goals); BM_RunGround: the whole `utto
// ground` (read the PLY, text encoder, the computation, write goals.json, map.pgm/yaml, the PNG).
// Run: build/bench/bench_ground --benchmark_out=bench/results/ground.json
// --benchmark_out_format=json
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "bench_context.hpp"
#include "utto/ground/grounder.hpp"
#include "utto/io/ply.hpp"
#include "utto/pipelines/ground.hpp"
#include "utto/pipelines/threading.hpp"
#include "utto/synth/room.hpp"

namespace {
namespace fs = std::filesystem;

constexpr int64_t kTargetVertices = 500000;
const std::vector<int32_t> kQueryIds = {5, 6, 7, 8};  // chair, sofa, table, door (NYU40)

struct BenchMap {
    utto::core::Scene scene;
    std::vector<int32_t> labels;
    std::vector<float> confidence;
    std::string path;
};

const BenchMap& Map() {
    static const BenchMap map = [] {
        BenchMap m;
        utto::synth::RoomOptions ro;
        ro.seed = 7;
        ro.generator = 1;  // the rooms the recorded results were measured on
        double edge = 0.1;
        for (int k = 0; k < 3; ++k) {
            ro.max_edge_m = edge;
            m.scene = utto::synth::GenerateRoom(ro).mesh;
            const double ratio = static_cast<double>(m.scene.NumVertices()) / kTargetVertices;
            if (std::abs(ratio - 1) < 0.05) break;
            edge = std::max(0.02, edge * std::sqrt(ratio));  // RoomOptions::max_edge_m >= 0.02
        }
        const auto& l = m.scene.scalars.at("label");
        m.labels.assign(l.begin(), l.end());
        uint64_t x = 0x9E3779B97F4A7C15ULL;
        for (size_t v = 0; v < m.labels.size(); ++v) {
            x ^= x << 13, x ^= x >> 7, x ^= x << 17;
            m.confidence.push_back(0.5f + 0.5f * static_cast<float>(x >> 40) / 16777216.0f);
        }
        auto& conf = m.scene.scalars["confidence"];
        conf.assign(m.confidence.begin(), m.confidence.end());
        m.path =
            (fs::temp_directory_path() / ("utto-bench-ground-" + std::to_string(getpid()) + ".ply"))
                .string();
        utto::io::WritePly(m.path, m.scene);
        benchmark::AddCustomContext("map_vertices", std::to_string(m.scene.NumVertices()));
        benchmark::AddCustomContext("map_triangles", std::to_string(m.scene.faces.rows()));
        benchmark::AddCustomContext("map_subdivision_m", std::to_string(ro.max_edge_m));
        return m;
    }();
    return map;
}

void BM_Grounder(benchmark::State& state) {
    const BenchMap& m = Map();
    const int threads = static_cast<int>(state.range(0));
    utto::ground::GroundTimings t;
    int64_t candidates = 0, samples = 0;
    for (auto _ : state) {
        utto::pipelines::RunInArena(threads, [&] {
            utto::ground::Grounder g(m.scene, m.labels, m.confidence, {}, std::nullopt);
            for (const int32_t id : kQueryIds)
                candidates += static_cast<int64_t>(g.Ground(id).candidates.size());
            t = g.timings();
            samples = static_cast<int64_t>(g.samples().Size());
        });
    }
    state.counters["vertices"] = static_cast<double>(m.scene.NumVertices());
    state.counters["samples"] = static_cast<double>(samples);
    state.counters["candidates_per_run"] =
        static_cast<double>(candidates) / static_cast<double>(state.iterations());
    state.counters["samples_s"] = t.samples_s;
    state.counters["floor_s"] = t.floor_s;
    state.counters["grid_s"] = t.grid_s;
    state.counters["start_paths_s"] = t.paths_s;
    state.counters["classes_goals_s"] = t.classes_s;
}
BENCHMARK(BM_Grounder)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(5);

void BM_RunGround(benchmark::State& state) {
    const BenchMap& m = Map();
    utto::pipelines::GroundConfig cfg;
    cfg.map = m.path;
    cfg.queries = {"chair", "sofa", "table", "door"};
    cfg.start = Eigen::Vector2d(2.0, 2.0);
    cfg.threads = static_cast<int>(state.range(0));
    cfg.out_dir =
        (fs::temp_directory_path() / ("utto-bench-ground-out-" + std::to_string(getpid())))
            .string();
    utto::pipelines::GroundReport r;
    for (auto _ : state) {
        fs::remove_all(cfg.out_dir);
        r = utto::pipelines::RunGround(cfg);
    }
    fs::remove_all(cfg.out_dir);
    state.counters["read_s"] = r.read_s;
    state.counters["text_s"] = r.text_s;
    state.counters["grid_s"] =
        r.timings.samples_s + r.timings.floor_s + r.timings.grid_s + r.timings.paths_s;
    state.counters["classes_goals_s"] = r.timings.classes_s;
    state.counters["write_s"] = r.write_s;
    state.counters["candidates"] = r.candidates;
}
BENCHMARK(BM_RunGround)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

}  // namespace

int main(int argc, char** argv) {
    utto::app::ConfigureHeap();
    utto::bench::DescribeMachine();
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    Map();
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    fs::remove(Map().path);
    return 0;
}

// phi_v (docs/method.md §2.3) on a ~150k-vertex SynthRooms mesh: R = 12 Embree depth renderings at
// 320x240, turbo colourisation, the built-in image encoder and z-buffer back-projection.
// Run: build/bench/bench_phi --benchmark_out=bench/results/phi.json
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <fstream>
#include <string>

#include "bench_context.hpp"
#include "bench_scenes.hpp"
#include "utto/models/builtin_image_encoder.hpp"
#include "utto/pipelines/phi.hpp"

namespace {

using namespace utto;

void BM_Phi(benchmark::State& state) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism,
                              static_cast<size_t>(state.range(0)));
    const core::Scene& mesh = bench::Room150k().mesh;
    const models::BuiltinImageEncoder enc;
    pipelines::PhiResult r;
    double render = 0, encode = 0, back = 0;
    for (auto _ : state) {
        r = pipelines::ComputeVertexFeatures(mesh, enc, pipelines::PhiOptions{});
        render += r.render_seconds;
        encode += r.encode_seconds;
        back += r.backproject_seconds;
    }
    const auto it = static_cast<double>(state.iterations());
    state.counters["vertices"] = static_cast<double>(mesh.NumVertices());
    state.counters["seen_fraction"] = static_cast<double>(r.seen_vertices) / mesh.NumVertices();
    state.counters["render_s"] = render / it;
    state.counters["encode_s"] = encode / it;
    state.counters["backproject_s"] = back / it;
}
BENCHMARK(BM_Phi)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

}  // namespace

int main(int argc, char** argv) {
    utto::bench::DescribeMachine();
    benchmark::Initialize(&argc, argv);
    const synth::Room& room = bench::Room150k();
    benchmark::AddCustomContext("scene", "synth seed 7, max_edge_m tuned to >= 150k vertices: " +
                                             std::to_string(room.mesh.NumVertices()) +
                                             " vertices, " +
                                             std::to_string(room.mesh.faces.rows()) + " triangles");
    benchmark::AddCustomContext("phi", "R = 12 views, 320x240, hfov 90, builtin encoder (e = 26)");
    std::ifstream load("/proc/loadavg");
    std::string loadavg;
    std::getline(load, loadavg);
    benchmark::AddCustomContext("loadavg_at_start", loadavg);
    benchmark::AddCustomContext("note", "real_time is wall clock on a shared 2-core machine");
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}

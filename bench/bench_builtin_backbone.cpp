// The built-in backbone on a ~150k-vertex SynthRooms validation room (surface samples at 3 cm),
// on 2 threads: total Embed and its stages (voxelise, descriptors, MLP).
// Run: build/bench/bench_builtin_backbone --benchmark_out=bench/results/builtin_backbone.json
//      --benchmark_out_format=json
#include <benchmark/benchmark.h>
#include <tbb/task_arena.h>

#include "bench_context.hpp"
#include "utto/models/builtin_backbone.hpp"
#include "utto/training/backbone_training_data.hpp"

namespace {

const utto::training::LabelledPoints& Room() {
    static const utto::training::LabelledPoints p =
        utto::training::RoomSurfaceSamples(0, 0.03, 0.0, 1);
    return p;
}

const utto::models::BuiltinBackbone& Model() {
    static const utto::models::BuiltinBackbone m =
        utto::models::BuiltinBackbone::Load(utto::models::DefaultBuiltinBackboneWeights());
    return m;
}

void BM_BuiltinEmbed(benchmark::State& state) {
    const auto& p = Room();
    const auto& m = Model();
    tbb::task_arena arena(static_cast<int>(state.range(0)));
    for (auto _ : state) {
        arena.execute([&] { benchmark::DoNotOptimize(m.Embed(p.positions, p.normals)); });
    }
    state.counters["vertices"] = static_cast<double>(p.positions.rows());
}

void BM_Stage(benchmark::State& state) {
    const auto& p = Room();
    const auto& m = Model();
    tbb::task_arena arena(2);
    const utto::models::VoxelGrid g = utto::models::Voxelize(p.positions, p.normals, 0.02f);
    const utto::core::MatrixXfR d = utto::models::ComputeDescriptors(g, m.descriptor_options());
    for (auto _ : state) {
        arena.execute([&] {
            if (state.range(0) == 0)
                benchmark::DoNotOptimize(utto::models::Voxelize(p.positions, p.normals, 0.02f));
            if (state.range(0) == 1)
                benchmark::DoNotOptimize(
                    utto::models::ComputeDescriptors(g, m.descriptor_options()));
            if (state.range(0) == 2) benchmark::DoNotOptimize(m.weights().mlp.Forward(d));
        });
    }
    state.counters["voxels"] = static_cast<double>(g.NumVoxels());
    state.SetLabel(state.range(0) == 0 ? "voxelise" : state.range(0) == 1 ? "descriptors" : "mlp");
}

}  // namespace

BENCHMARK(BM_BuiltinEmbed)->Arg(2)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Stage)->DenseRange(0, 2)->Unit(benchmark::kMillisecond)->UseRealTime();

UTTO_BENCHMARK_MAIN();

// UTTO refinement benchmarks (issue: V = 50k, 150k, 500k; C = 20, M = 8, d = 768, k = 10 for both
// graphs). The backbone is excluded: per-view embeddings are synthesised in memory beforehand.
// Run: build/bench/bench_refine --benchmark_out=bench/results/refine.json
// --benchmark_out_format=json

#include <benchmark/benchmark.h>
#include <tbb/parallel_for.h>

#include <memory>

#include "bench_context.hpp"
#include "utto/core/consistency_system.hpp"
#include "utto/core/memory.hpp"
#include "utto/core/random.hpp"
#include "utto/core/refine.hpp"
#include "utto/core/spatial_order.hpp"

namespace {

using utto::core::MatrixXfR;

constexpr int kClasses = 20, kViews = 8, kDim = 768, kPhiDim = 32;

/// Deterministic, fast noise in [-1, 1) from a hash of (seed, index): the splitmix64 mix of
/// seed * golden + i (Mix64 adds the golden ratio itself).
inline float Noise(uint64_t seed, uint64_t i) {
    const uint64_t z = utto::core::Mix64((seed - 1) * 0x9E3779B97F4A7C15ull + i);
    return static_cast<float>(static_cast<double>(z >> 40) * 0x1.0p-23 - 1.0);
}

/// A room-sized slab of V vertices in class stripes with M noisy views of d-dim embeddings.
struct Data {
    utto::core::Points3f positions, normals;
    utto::core::MatrixXfR prototypes, phi;
    std::vector<utto::core::MatrixXfR> views;
};

const Data& GetData(int64_t n) {
    static int64_t cached_n = -1;
    static std::unique_ptr<Data> cached;
    if (cached && cached_n == n) return *cached;
    cached.reset();  // keep one size in memory at a time
    auto d = std::make_unique<Data>();
    d->positions.resize(n, 3);
    d->normals.resize(n, 3);
    std::vector<int> truth(static_cast<size_t>(n));
    for (int64_t i = 0; i < n; ++i) {
        const float x = 8.0f * 0.5f * (Noise(1, static_cast<uint64_t>(3 * i)) + 1.0f);
        d->positions.row(i) << x, 3.0f * (Noise(1, static_cast<uint64_t>(3 * i + 1)) + 1.0f),
            1.5f * (Noise(1, static_cast<uint64_t>(3 * i + 2)) + 1.0f);
        d->normals.row(i) << 0.0f, 0.0f, 1.0f;
        truth[static_cast<size_t>(i)] =
            std::min(kClasses - 1, static_cast<int>(x / 8.0f * kClasses));
    }
    d->prototypes.resize(kClasses, kDim);
    for (int64_t i = 0; i < d->prototypes.size(); ++i)
        d->prototypes.data()[i] = Noise(2, static_cast<uint64_t>(i));
    d->prototypes.rowwise().normalize();
    d->views.resize(kViews);
    for (int m = 0; m < kViews; ++m) {
        utto::core::MatrixXfR& h = d->views[static_cast<size_t>(m)];
        h.resize(n, kDim);
        utto::core::AdviseHugePages(h);
        tbb::parallel_for(int64_t{0}, n, [&](int64_t i) {
            const auto base = static_cast<uint64_t>(i) * kDim;
            for (int k = 0; k < kDim; ++k) {
                h(i, k) =
                    d->prototypes(truth[static_cast<size_t>(i)], k) +
                    0.06f * Noise(3, base + static_cast<uint64_t>(k)) +
                    0.05f * Noise(10 + static_cast<uint64_t>(m), base + static_cast<uint64_t>(k));
            }
        });
    }
    d->phi.resize(n, kPhiDim);
    tbb::parallel_for(int64_t{0}, n, [&](int64_t i) {
        for (int k = 0; k < kPhiDim; ++k) {
            d->phi(i, k) = (k == truth[static_cast<size_t>(i)] % kPhiDim ? 1.0f : 0.0f) +
                           0.3f * Noise(4, static_cast<uint64_t>(i * kPhiDim + k));
        }
    });
    cached = std::move(d);
    cached_n = n;
    return *cached;
}

utto::core::RefineInputs Inputs(const Data& d, std::vector<utto::core::FeatureView>* fv) {
    fv->clear();
    for (const utto::core::MatrixXfR& v : d.views) fv->push_back({v.data(), v.rows(), v.cols()});
    utto::core::RefineInputs in;
    in.positions = &d.positions;
    in.normals = &d.normals;
    in.views = *fv;
    in.prototypes = &d.prototypes;
    in.phi = &d.phi;
    return in;
}

void BM_Refine(benchmark::State& state) {
    const Data& d = GetData(state.range(0));
    std::vector<utto::core::FeatureView> fv;
    const utto::core::RefineInputs in = Inputs(d, &fv);
    utto::core::RefineResult r;
    double cpu = 0.0, sys = 0.0;
    long faults = 0;
    for (auto _ : state) {
        const auto f0 = utto::bench::Usage::Now();
        r = utto::core::Refine(in, utto::core::RefineOptions());
        benchmark::DoNotOptimize(r.probs.data());
        const auto f1 = utto::bench::Usage::Now();
        cpu += f1.cpu_s - f0.cpu_s;
        sys += f1.system_s - f0.system_s;
        faults += f1.faults - f0.faults;
    }
    const auto iters = static_cast<double>(state.iterations());
    state.counters["process_cpu_s"] = cpu / iters;
    state.counters["system_cpu_s"] = sys / iters;
    state.counters["minor_faults"] = static_cast<double>(faults) / iters;
    state.counters["vertices"] = static_cast<double>(state.range(0));
    state.counters["tta_s"] = r.timings.tta_s;
    state.counters["prototypes_s"] = r.timings.prototypes_s;
    state.counters["graphs_s"] = r.timings.graphs_s;
    state.counters["solve_s"] = r.timings.solve_s;
    state.counters["cg_iterations"] = r.solve.iterations;
    state.counters["cg_residual"] = r.solve.relative_residual;
    state.counters["cg_restarts"] = r.solve.restarts;
}

void BM_Solve(benchmark::State& state) {
    const Data& d = GetData(state.range(0));
    std::vector<utto::core::FeatureView> fv;
    const utto::core::RefineInputs in = Inputs(d, &fv);
    const utto::core::RefineResult r = utto::core::Refine(in, utto::core::RefineOptions());
    const utto::core::RefineOptions opt;
    // The same vertex order as Refine uses internally.
    const std::vector<int32_t> order = utto::core::MortonOrder(d.positions);
    const utto::core::Points3f pos = utto::core::GatherRows(d.positions, order),
                               nrm = utto::core::GatherRows(d.normals, order);
    const utto::core::SparseGraph geo =
        utto::core::BuildGeometricGraph(pos, nrm, utto::core::Faces3i(), opt.geo);
    const utto::core::SparseGraph sem =
        utto::core::BuildFeatureGraph(utto::core::GatherRows(d.phi, order), pos, opt.sem);
    std::vector<float> w(order.size());
    for (size_t i = 0; i < order.size(); ++i) w[i] = r.weights[static_cast<size_t>(order[i])];
    const utto::core::ConsistencySystem sys(w, geo, opt.lambda_g, sem, opt.lambda_s);
    const utto::core::MatrixXfR y = utto::core::GatherRows(r.adapted_unary, order);
    const utto::core::MatrixXdR b = sys.RightHandSide(y);
    utto::core::CgWorkspace work;
    utto::core::CgSummary s;
    double cpu = 0.0;
    for (auto _ : state) {
        const double c0 = utto::bench::ProcessCpuSeconds();
        utto::core::MatrixXdR x = y.cast<double>();
        s = utto::core::BlockCg(sys, b, x, work, opt.cg);
        benchmark::DoNotOptimize(x.data());
        cpu += utto::bench::ProcessCpuSeconds() - c0;
    }
    state.counters["process_cpu_s"] = cpu / static_cast<double>(state.iterations());
    state.counters["vertices"] = static_cast<double>(state.range(0));
    state.counters["nonzeros"] = static_cast<double>(sys.NonZeros());
    state.counters["cg_iterations"] = s.iterations;
}

void BM_Tta(benchmark::State& state) {
    const Data& d = GetData(state.range(0));
    std::vector<utto::core::FeatureView> fv;
    const utto::core::RefineInputs in = Inputs(d, &fv);
    double cpu = 0.0;
    for (auto _ : state) {
        const double c0 = utto::bench::ProcessCpuSeconds();
        utto::core::TtaResult t =
            utto::core::AggregateViews(in.views, d.prototypes, utto::core::TtaOptions());
        benchmark::DoNotOptimize(t.unary.data());
        cpu += utto::bench::ProcessCpuSeconds() - c0;
    }
    state.counters["process_cpu_s"] = cpu / static_cast<double>(state.iterations());
}

void BM_Graphs(benchmark::State& state) {
    const Data& d = GetData(state.range(0));
    utto::core::RefineOptions opt;
    opt.sem.search_dims = static_cast<int>(state.range(1));
    opt.sem.candidates = static_cast<int>(state.range(2));
    int64_t edges = 0;
    double cpu = 0.0;
    for (auto _ : state) {
        const double c0 = utto::bench::ProcessCpuSeconds();
        const utto::core::SparseGraph geo =
            utto::core::BuildGeometricGraph(d.positions, d.normals, utto::core::Faces3i(), opt.geo);
        const utto::core::SparseGraph sem =
            utto::core::BuildFeatureGraph(d.phi, d.positions, opt.sem);
        edges = geo.NumEdges() + sem.NumEdges();
        benchmark::DoNotOptimize(edges);
        cpu += utto::bench::ProcessCpuSeconds() - c0;
    }
    state.counters["process_cpu_s"] = cpu / static_cast<double>(state.iterations());
    state.counters["edges"] = static_cast<double>(edges);
}

/// One stage at a time at 150k, for profiling: 0 geometric kNN graph, 1 feature graph,
/// 2 operator application A X (both graphs), 3 A X with the geometric graph only.
void BM_Stage(benchmark::State& state) {
    const Data& d = GetData(state.range(0));
    const utto::core::RefineOptions opt;
    const std::vector<int32_t> order = utto::core::MortonOrder(d.positions);
    const utto::core::Points3f pos = utto::core::GatherRows(d.positions, order),
                               nrm = utto::core::GatherRows(d.normals, order);
    const utto::core::MatrixXfR phi = utto::core::GatherRows(d.phi, order);
    const int stage = static_cast<int>(state.range(1));
    utto::core::SparseGraph geo, sem;
    if (stage >= 2) {
        geo = utto::core::BuildGeometricGraph(pos, nrm, utto::core::Faces3i(), opt.geo);
        if (stage == 2) sem = utto::core::BuildFeatureGraph(phi, pos, opt.sem);
    }
    const std::vector<float> w(order.size(), 0.5f);
    const utto::core::ConsistencySystem sys(w, geo, opt.lambda_g, sem, opt.lambda_s);
    const utto::core::MatrixXdR x = utto::core::MatrixXdR::Constant(state.range(0), kClasses, 0.05);
    utto::core::MatrixXdR y(x.rows(), x.cols());
    double cpu = 0.0;
    for (auto _ : state) {
        const double c0 = utto::bench::ProcessCpuSeconds();
        if (stage == 0) {
            benchmark::DoNotOptimize(
                utto::core::BuildGeometricGraph(pos, nrm, utto::core::Faces3i(), opt.geo)
                    .col.data());
        } else if (stage == 1) {
            benchmark::DoNotOptimize(utto::core::BuildFeatureGraph(phi, pos, opt.sem).col.data());
        } else {
            sys.Apply(x, y);
            benchmark::DoNotOptimize(y.data());
        }
        cpu += utto::bench::ProcessCpuSeconds() - c0;
    }
    state.counters["process_cpu_s"] = cpu / static_cast<double>(state.iterations());
    state.counters["nonzeros"] = static_cast<double>(sys.NonZeros());
}

}  // namespace

BENCHMARK(BM_Stage)
    ->Args({150000, 0})
    ->Args({150000, 1})
    ->Args({150000, 2})
    ->Args({150000, 3})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(5);
BENCHMARK(BM_Tta)->Arg(150000)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(10);
BENCHMARK(BM_Graphs)
    ->Args({150000, 4, 3})
    ->Args({150000, 8, 3})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1);
BENCHMARK(BM_Solve)
    ->Arg(50000)
    ->Arg(150000)
    ->Arg(500000)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Repetitions(5)
    ->ReportAggregatesOnly(false)
    ->Iterations(1);
BENCHMARK(BM_Refine)
    ->Arg(50000)
    ->Arg(150000)
    ->Arg(500000)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Repetitions(5)
    ->ReportAggregatesOnly(false)
    ->Iterations(1);

UTTO_BENCHMARK_MAIN();

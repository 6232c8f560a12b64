// Evaluation with nearest-vertex transfer on 1M-vertex scenes (target: < 2 s on 2 cores).
// Run: build/bench/bench_eval --benchmark_out=bench/results/eval.json --benchmark_out_format=json
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <thread>

#include "utto/eval/confusion.hpp"
#include "utto/eval/metrics.hpp"
#include "utto/eval/transfer.hpp"
#include "utto/io/ply.hpp"
#include "utto/pipelines/evaluate.hpp"
#include "utto/pipelines/threading.hpp"

namespace {
namespace fs = std::filesystem;
using utto::core::Points3f;

constexpr int kVertices = 1000000;

// A point on the surface of a 6 x 5 x 3 m room, sampled by area; its NYU40 label depends on the
// surface and on a 0.5 m grid cell (walls carry pictures, doors, windows; the floor furniture).
int LabelAt(float x, float y, float z) {
    static const int kObjects[] = {3,  4,  5,  6,  7,  8,  9,  10, 11, 12,
                                   14, 16, 24, 28, 33, 34, 36, 39, 13, 0};
    const int cell =
        static_cast<int>(x * 2) * 131 + static_cast<int>(y * 2) * 31 + static_cast<int>(z * 2) * 7;
    if (z < 0.01f) return cell % 5 == 0 ? kObjects[cell % 20] : 2;
    if (z > 2.99f) return 22;
    return cell % 4 == 0 ? kObjects[(cell / 4) % 20] : 1;
}

utto::core::Points3f SampleRoom(uint32_t seed, std::vector<int32_t>* labels, double noise) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    utto::core::Points3f p(kVertices, 3);
    labels->resize(kVertices);
    const float area[6] = {30, 30, 18, 18, 15, 15};  // floor, ceiling, 2 long walls, 2 short walls
    for (int i = 0; i < kVertices; ++i) {
        float a = u(rng) * 126.0f;
        int f = 0;
        while (f < 5 && a > area[f]) a -= area[f++];
        const float s = u(rng), t = u(rng);
        float x = 0, y = 0, z = 0;
        switch (f) {
            case 0:
                x = 6 * s, y = 5 * t, z = 0;
                break;
            case 1:
                x = 6 * s, y = 5 * t, z = 3;
                break;
            case 2:
                x = 6 * s, y = 0, z = 3 * t;
                break;
            case 3:
                x = 6 * s, y = 5, z = 3 * t;
                break;
            case 4:
                x = 0, y = 5 * s, z = 3 * t;
                break;
            default:
                x = 6, y = 5 * s, z = 3 * t;
                break;
        }
        p.row(i) << x, y, z;
        int label = LabelAt(x, y, z);
        if (u(rng) < noise) label = static_cast<int>(u(rng) * 41.0f) % 41;
        (*labels)[static_cast<size_t>(i)] = label;
    }
    return p;
}

struct Data {
    utto::core::Points3f gt_points, pred_points;
    std::vector<int32_t> gt_labels, pred_labels;
    std::string dir, gt_ply, pred_ply;
    Data() {
        gt_points = SampleRoom(1, &gt_labels, 0.0);
        pred_points = SampleRoom(2, &pred_labels, 0.1);  // another vertex set, 10% label noise
        dir = (fs::temp_directory_path() / ("utto-bench-eval-" + std::to_string(::getpid())))
                  .string();
        fs::create_directories(dir);
        gt_ply = dir + "/gt.ply";
        pred_ply = dir + "/pred.ply";
        auto write = [](const std::string& path, const utto::core::Points3f& p,
                        const std::vector<int32_t>& l) {
            utto::core::Scene s;
            s.positions = p;
            s.scalars["label"].assign(l.begin(), l.end());
            utto::io::WritePly(path, s);
        };
        write(gt_ply, gt_points, gt_labels);
        write(pred_ply, pred_points, pred_labels);
    }
    ~Data() { fs::remove_all(dir); }
};

Data& Shared() {
    static Data data;
    return data;
}

// Transfer + confusion + metrics, in memory.
void BM_EvalInMemory1M(benchmark::State& state) {
    Data& d = Shared();
    const auto set = utto::eval::BuiltinLabelSet("scannet20");
    const int threads = static_cast<int>(state.range(0));
    double miou = 0;
    int64_t missed = 0;
    for (auto _ : state) {
        utto::pipelines::RunInArena(threads, [&]() {
            const auto labels =
                utto::eval::TransferLabels(d.gt_points, d.pred_points, d.pred_labels, {});
            const auto m =
                utto::eval::ComputeMetrics(utto::eval::Accumulate(d.gt_labels, labels, set), set,
                                           utto::eval::Convention::kScanNet);
            miou = m.mean_iou;
            missed = m.missed;
        });
    }
    state.counters["miou"] = miou;
    state.counters["missed"] = static_cast<double>(missed);
    state.counters["vertices"] = kVertices;
}

// The whole `utto eval`: read both binary PLYs, hash them, transfer, score, write metrics.json.
void BM_EvalFiles1M(benchmark::State& state) {
    Data& d = Shared();
    const int threads = static_cast<int>(state.range(0));
    utto::pipelines::EvalOptions options;
    double miou = 0;
    for (auto _ : state) {
        utto::pipelines::RunInArena(threads, [&]() {
            miou = utto::pipelines::RunEval(d.pred_ply, d.gt_ply, options, d.dir + "/metrics.json")
                       .metrics.mean_iou;
        });
    }
    state.counters["miou"] = miou;
    state.counters["vertices"] = kVertices;
    state.counters["ply_bytes"] = static_cast<double>(fs::file_size(d.gt_ply));
}

BENCHMARK(BM_EvalInMemory1M)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(3);
BENCHMARK(BM_EvalFiles1M)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(3);

std::string CpuModel() {
    std::ifstream in("/proc/cpuinfo");
    std::string line;
    while (std::getline(in, line)) {
        if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
    }
    return "unknown";
}

}  // namespace

int main(int argc, char** argv) {
    benchmark::AddCustomContext("cpu_model", CpuModel());
    benchmark::AddCustomContext("hardware_threads",
                                std::to_string(std::thread::hardware_concurrency()));
    benchmark::AddCustomContext(
        "note", "Arg = TBB worker threads; the machine's 2 cores are shared with other jobs");
    benchmark::Initialize(&argc, argv);
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}

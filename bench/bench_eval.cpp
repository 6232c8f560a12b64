// Evaluation with nearest-vertex transfer on 1M-vertex scenes, in memory and through the files
// (target: <= 0.5 s in memory on 2 cores; the command as a process is timed by bench_commands).
// Run: build/bench/bench_eval --benchmark_out=bench/results/eval.json --benchmark_out_format=json
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <thread>

#include "eval_scenes.hpp"
#include "utto/eval/confusion.hpp"
#include "utto/eval/metrics.hpp"
#include "utto/eval/transfer.hpp"
#include "utto/io/ply.hpp"
#include "utto/pipelines/evaluate.hpp"
#include "utto/pipelines/threading.hpp"

namespace {
namespace fs = std::filesystem;
using utto::core::Points3f;

constexpr int kVertices = utto::bench::kEvalVertices;

using utto::bench::SampleRoom;

struct Data {
    utto::core::Points3f gt_points, pred_points;
    std::vector<int32_t> gt_labels, pred_labels;
    std::string dir, gt_ply, pred_ply;
    Data() {
        gt_points = SampleRoom(1, kVertices, &gt_labels, 0.0);
        pred_points =
            SampleRoom(2, kVertices, &pred_labels, 0.1);  // another vertex set, 10% label noise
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

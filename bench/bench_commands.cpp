// Whole `utto` commands as processes (what a user and every script sees): wall time from spawn to
// exit, with the child's CPU time and peak resident memory as counters, and the stages the
// command's own run record times (`time_s` in run.json: read, compute, write) as t_* counters.
// Start-up is timed on commands that do nothing else (--version, a subcommand's --help). The
// inputs are made once per process in a temporary folder: the planted refinement problem
// (C = 20, M = 8, d = 64 and d = 768), two 1M-vertex labelled PLYs, a 150k-vertex room mesh and a
// 1M-point cloud surface-sampled from a SynthRooms room; the TUM reconstruction runs when
// UTTO_DATA_DIR holds tum_fr1_xyz.
// Run: UTTO_DATA_DIR=../shared/data build/bench/bench_commands
//        --benchmark_out=bench/results/commands.json --benchmark_out_format=json
#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "../tests/support/planted.hpp"
#include "bench_context.hpp"
#include "bench_scenes.hpp"
#include "eval_scenes.hpp"
#include "utto/io/npy.hpp"
#include "utto/io/ply.hpp"
#include "utto/io/provenance.hpp"

extern char** environ;

namespace {

namespace bench = utto::bench;
namespace core = utto::core;
namespace io = utto::io;
namespace synth = utto::synth;
namespace testing = utto::testing;

struct Child {
    double wall_s = 0.0, cpu_s = 0.0;
    long max_rss_kb = 0;
};

/// Runs `args` (argv[0] is the utto binary) with stdout and stderr to /dev/null.
Child Run(const std::vector<std::string>& args) {
    std::vector<char*> argv;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
    const auto start = std::chrono::steady_clock::now();
    pid_t pid = 0;
    if (posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ) != 0) {
        posix_spawn_file_actions_destroy(&actions);
        return {};
    }
    int status = 0;
    rusage usage{};
    wait4(pid, &status, 0, &usage);
    const auto end = std::chrono::steady_clock::now();
    posix_spawn_file_actions_destroy(&actions);
    Child c;
    c.wall_s = std::chrono::duration<double>(end - start).count();
    c.cpu_s = static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
              1e-6 * static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
    c.max_rss_kb = usage.ru_maxrss;
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) c.wall_s = -1.0;
    return c;
}

namespace fs = std::filesystem;

/// The process's scratch folder for the inputs, removed at exit.
struct Scratch {
    fs::path dir =
        fs::temp_directory_path() / ("utto-bench-commands-" + std::to_string(::getpid()));
    Scratch() { fs::create_directories(dir); }
    ~Scratch() { fs::remove_all(dir); }
};

const fs::path& Dir() {
    static const Scratch scratch;
    return scratch.dir;
}

void MustRun(const std::vector<std::string>& args) {
    if (Run(args).wall_s < 0) {
        std::string line;
        for (const std::string& a : args) line += a + " ";
        std::fprintf(stderr, "bench_commands: input preparation failed: %s\n", line.c_str());
        std::exit(1);
    }
}

/// The planted refinement problem at `dim`: scene, tta-plan views, features, text and classes.
struct Planted {
    std::string scene, plan, features, text, classes;
    double feature_bytes = 0;
};

const Planted& PlantedProblem(int dim) {
    static std::map<int, Planted> made;
    auto it = made.find(dim);
    if (it != made.end()) return it->second;
    const fs::path d = Dir() / ("planted_" + std::to_string(dim));
    fs::create_directories(d);
    const testing::PlantedScene p = testing::MakePlantedScene(150000, 20, dim, 1);
    Planted out;
    out.scene = (d / "scene.ply").string();
    io::WritePly(out.scene, p.scene);
    MustRun({UTTO_BINARY, "--quiet", "tta-plan", "--scene", out.scene, "--out",
             (d / "plan").string(), "--views", "8"});
    out.plan = (d / "plan" / "plan.json").string();
    out.features = (d / "view_{m}.npy").string();
    for (int m = 0; m < 8; ++m) {
        const core::MatrixXfR h = testing::PlantedView(p, m, 0.6f, 0.6f, 7);
        const std::string path = (d / ("view_" + std::to_string(m) + ".npy")).string();
        io::WriteNpy(path, h);
        out.feature_bytes += static_cast<double>(fs::file_size(path));
    }
    out.text = (d / "text.npy").string();
    io::WriteNpy(out.text, p.prototypes);
    out.classes = (d / "classes.txt").string();
    std::ofstream classes(out.classes);
    for (int c = 0; c < 20; ++c) classes << "class" << c << "\n";
    return made.emplace(dim, out).first->second;
}

/// Two 1M-vertex labelled PLYs of the same room, different vertices (bench_eval's scene).
const std::pair<std::string, std::string>& EvalPair() {
    static const std::pair<std::string, std::string> paths = [] {
        auto write = [](const std::string& path, uint32_t seed, double noise) {
            std::vector<int32_t> labels;
            core::Scene s;
            s.positions = bench::SampleRoom(seed, bench::kEvalVertices, &labels, noise);
            s.scalars["label"].assign(labels.begin(), labels.end());
            io::WritePly(path, s);
        };
        const std::string gt = (Dir() / "eval_gt.ply").string(),
                          pred = (Dir() / "eval_pred.ply").string();
        write(gt, 1, 0.0);
        write(pred, 2, 0.1);
        return std::make_pair(gt, pred);
    }();
    return paths;
}

/// bench::Room150k()'s geometry (mesh, no labels) as a PLY.
const std::string& Room150kPly() {
    static const std::string path = [] {
        const std::string p = (Dir() / "room150k.ply").string();
        io::WritePly(p, bench::Room150kGeometry());
        return p;
    }();
    return path;
}

/// `n` points sampled by area from a SynthRooms room's surface: positions only, no faces or
/// normals (what a LiDAR or a point-cloud export gives).
std::string RoomCloudPly(int64_t n) {
    const std::string path = (Dir() / ("cloud_" + std::to_string(n) + ".ply")).string();
    if (fs::exists(path)) return path;
    synth::RoomOptions o;
    o.seed = 7;
    o.generator = 1;  // the rooms the recorded results were measured on
    const core::Scene& mesh = synth::GenerateRoom(o).mesh;
    std::vector<double> cumulative;
    double total = 0.0;
    for (Eigen::Index f = 0; f < mesh.faces.rows(); ++f) {
        const Eigen::Vector3f a = mesh.positions.row(mesh.faces(f, 0)),
                              b = mesh.positions.row(mesh.faces(f, 1)),
                              c = mesh.positions.row(mesh.faces(f, 2));
        total += 0.5 * static_cast<double>((b - a).cross(c - a).norm());
        cumulative.push_back(total);
    }
    std::mt19937_64 rng(n);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    core::Scene cloud;
    cloud.positions.resize(n, 3);
    for (int64_t i = 0; i < n; ++i) {
        const auto f = static_cast<Eigen::Index>(
            std::lower_bound(cumulative.begin(), cumulative.end(), u(rng) * total) -
            cumulative.begin());
        const Eigen::Index g = std::min<Eigen::Index>(f, mesh.faces.rows() - 1);
        double s = u(rng), t = u(rng);
        if (s + t > 1.0) s = 1.0 - s, t = 1.0 - t;
        const Eigen::Vector3f a = mesh.positions.row(mesh.faces(g, 0)),
                              b = mesh.positions.row(mesh.faces(g, 1)),
                              c = mesh.positions.row(mesh.faces(g, 2));
        cloud.positions.row(i) =
            (a + static_cast<float>(s) * (b - a) + static_cast<float>(t) * (c - a)).transpose();
    }
    io::WritePly(path, cloud);
    return path;
}

/// Times `args` as a process; `record` (if any) is the run.json whose time_s stages become t_*
/// counters (the last run's). The output folder `out` is removed before every run.
void Command(benchmark::State& state, const std::vector<std::string>& args,
             const std::string& out = "", const std::string& record = "") {
    double cpu = 0.0;
    long rss = 0;
    for (auto _ : state) {
        if (!out.empty()) fs::remove_all(out);
        const Child c = Run(args);
        if (c.wall_s < 0) {
            state.SkipWithError("the command failed");
            return;
        }
        state.SetIterationTime(c.wall_s);
        cpu += c.cpu_s;
        rss = std::max(rss, c.max_rss_kb);
    }
    state.counters["child_cpu_s"] = benchmark::Counter(cpu, benchmark::Counter::kAvgIterations);
    state.counters["child_peak_rss_mb"] = static_cast<double>(rss) / 1024.0;
    if (!record.empty() && fs::exists(record)) {
        const nlohmann::json doc = io::ReadJson(record);
        if (doc.contains("time_s")) {
            for (const auto& [stage, seconds] : doc["time_s"].items()) {
                if (seconds.is_number()) state.counters["t_" + stage] = seconds.get<double>();
            }
        }
    }
}

void BM_Version(benchmark::State& state) { Command(state, {UTTO_BINARY, "--version"}); }
void BM_EvalHelp(benchmark::State& state) { Command(state, {UTTO_BINARY, "eval", "--help"}); }
void BM_RefineHelp(benchmark::State& state) { Command(state, {UTTO_BINARY, "refine", "--help"}); }

/// `utto refine` on the planted 150k-vertex problem at d = range(0).
void BM_Refine150k(benchmark::State& state) {
    const Planted& p = PlantedProblem(static_cast<int>(state.range(0)));
    const std::string out = (Dir() / ("refine_out_" + std::to_string(state.range(0)))).string();
    Command(state,
            {UTTO_BINARY, "--quiet", "refine", "--scene", p.scene, "--plan", p.plan, "--features",
             p.features, "--text", p.text, "--classes", p.classes, "--out", out},
            out, out + "/run.json");
    state.counters["feature_gb"] = p.feature_bytes / 1e9;
}

/// The floor under refine at d = range(0): reading its feature files once with read(2), into
/// fresh memory (what a reader that copies pays) and into one reused buffer (the bandwidth).
void BM_ReadFeaturesOnce(benchmark::State& state) {
    const Planted& p = PlantedProblem(static_cast<int>(state.range(0)));
    const bool fresh = state.range(1) != 0;
    std::vector<char> reused(size_t{1} << 24);
    for (auto _ : state) {
        const auto start = std::chrono::steady_clock::now();
        for (int m = 0; m < 8; ++m) {
            const std::string path =
                (fs::path(p.features).parent_path() / ("view_" + std::to_string(m) + ".npy"))
                    .string();
            const int fd = ::open(path.c_str(), O_RDONLY);
            if (fresh) {
                std::vector<char> all(fs::file_size(path));
                size_t got = 0;
                while (got < all.size()) {
                    const ssize_t r = ::read(fd, all.data() + got, all.size() - got);
                    if (r <= 0) break;
                    got += static_cast<size_t>(r);
                }
                benchmark::DoNotOptimize(all.data());
            } else {
                while (::read(fd, reused.data(), reused.size()) > 0) benchmark::ClobberMemory();
            }
            ::close(fd);
        }
        state.SetIterationTime(
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    }
    state.counters["feature_gb"] = p.feature_bytes / 1e9;
}

/// `utto eval`, 1M vs 1M vertices with nearest-vertex transfer.
void BM_Eval1M(benchmark::State& state) {
    const auto& [gt, pred] = EvalPair();
    const std::string out = (Dir() / "eval_metrics.json").string();
    Command(state, {UTTO_BINARY, "--quiet", "eval", "--pred", pred, "--gt", gt, "--labelset",
                    "scannet20", "--out", out});
}

/// `utto segment` with the built-in models on the 150k-vertex room mesh.
void BM_SegmentMesh150k(benchmark::State& state) {
    const std::string out = (Dir() / "segment_mesh_out").string();
    Command(state,
            {UTTO_BINARY, "--quiet", "segment", "--scene", Room150kPly(), "--classes", "scannet20",
             "--out", out},
            out, out + "/run.json");
}

/// `utto segment` on a surface-sampled point cloud of range(0) points.
void BM_SegmentCloud(benchmark::State& state) {
    const std::string scene = RoomCloudPly(state.range(0));
    const std::string out = (Dir() / "segment_cloud_out").string();
    Command(state,
            {UTTO_BINARY, "--quiet", "segment", "--scene", scene, "--classes", "scannet20", "--out",
             out},
            out, out + "/run.json");
    state.counters["points"] = static_cast<double>(state.range(0));
}

/// `utto reconstruct` on TUM fr1/xyz (798 frames), when UTTO_DATA_DIR has it.
void BM_ReconstructTum(benchmark::State& state) {
    const char* data = std::getenv("UTTO_DATA_DIR");
    const fs::path input = fs::path(data ? data : "") / "tum_fr1_xyz";
    if (data == nullptr || !fs::exists(input)) {
        state.SkipWithError("UTTO_DATA_DIR/tum_fr1_xyz not found");
        for (auto _ : state) {
        }
        return;
    }
    const std::string out = (Dir() / "tum_out").string();
    Command(state, {UTTO_BINARY, "--quiet", "reconstruct", "--input", input.string(), "--out", out},
            out, out + "/run.json");
}

BENCHMARK(BM_Version)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond)
    ->Iterations(10)
    ->Repetitions(5);
BENCHMARK(BM_EvalHelp)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond)
    ->Iterations(10)
    ->Repetitions(5);
BENCHMARK(BM_RefineHelp)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond)
    ->Iterations(10)
    ->Repetitions(5);
BENCHMARK(BM_Refine150k)
    ->Arg(64)
    ->Arg(768)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->Repetitions(3);
BENCHMARK(BM_ReadFeaturesOnce)
    ->Args({768, 1})
    ->Args({768, 0})
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->Repetitions(3);
BENCHMARK(BM_Eval1M)->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(1)->Repetitions(5);
BENCHMARK(BM_SegmentMesh150k)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->Repetitions(3);
BENCHMARK(BM_SegmentCloud)
    ->Arg(250000)
    ->Arg(1000000)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->Repetitions(1);
BENCHMARK(BM_ReconstructTum)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->Repetitions(1);

}  // namespace

UTTO_BENCHMARK_MAIN();

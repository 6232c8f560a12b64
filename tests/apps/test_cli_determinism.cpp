// Determinism of the utto binary: synth, refine, segment, eval and reconstruct (with and without
// fragments) write byte-identical files for --threads 1, 2 and 4 and on a repeated run. Run
// records (*.json) are compared after dropping the fields that record wall-clock times, the
// thread count, the creation time and the command line, and after replacing the output folder's
// path by OUT: everything else, including every number, must be equal.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <filesystem>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "../common/temp_dir.hpp"
#include "../support/planted.hpp"
#include "../support/run_utto.hpp"
#include "utto/io/atomic_file.hpp"
#include "utto/io/npy.hpp"
#include "utto/io/ply.hpp"

namespace utto {
namespace {
namespace fs = std::filesystem;

using testing::RunUtto;

/// True for run-record fields that legitimately differ between runs.
bool VolatileKey(const std::string& key) {
    static const std::vector<std::string> kExact = {"time",         "utc",     "command",
                                                    "command_line", "threads", "timings",
                                                    "seconds",      "elapsed", "wall_s"};
    for (const std::string& k : kExact) {
        if (key == k) return true;
    }
    return key.ends_with("_s") || key.ends_with("_utc") || key.ends_with("_ms") ||
           key.ends_with("_seconds") || key.ends_with("_time") || key.starts_with("fps_");
}

void DropVolatile(nlohmann::json& j) {
    if (j.is_object()) {
        for (auto it = j.begin(); it != j.end();) {
            if (VolatileKey(it.key())) {
                it = j.erase(it);
            } else {
                DropVolatile(it.value());
                ++it;
            }
        }
    } else if (j.is_array()) {
        for (auto& v : j) DropVolatile(v);
    }
}

/// A JSON file's content without volatile fields, with `out` replaced by "OUT".
std::string NormalisedJson(const std::string& path, const std::string& out) {
    std::string text = testing::ReadBytes(path);
    for (size_t pos = text.find(out); pos != std::string::npos; pos = text.find(out, pos))
        text.replace(pos, out.size(), "OUT");
    nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
    if (j.is_discarded()) return text;
    DropVolatile(j);
    return j.dump(1);
}

/// Regular files under `root` (or `root` itself when it is a file), by relative path.
std::map<std::string, std::string> Files(const fs::path& root) {
    std::map<std::string, std::string> out;
    if (fs::is_regular_file(root)) {
        out["output file"] = root.string();
        return out;
    }
    for (const auto& e : fs::recursive_directory_iterator(root)) {
        if (e.is_regular_file()) out[fs::relative(e.path(), root).string()] = e.path().string();
    }
    return out;
}

class CliDeterminism : public ::testing::Test {
  protected:
    testing::TempDir dir_;

    /// Runs `args(out)` with --threads 1, 2, 4 and 1 again and expects every output file of the
    /// later runs to equal the first run's. `out_name` is the output folder or file name.
    void ExpectSameOutputs(const std::string& what,
                           const std::function<std::string(const std::string&)>& args,
                           const std::string& out_name = "out") {
        std::string reference_out;
        std::map<std::string, std::string> reference;
        int run = 0;
        for (const int threads : {1, 2, 4, 1}) {
            const std::string out = dir_.File(what + "-" + std::to_string(run++) + "-" + out_name);
            ASSERT_EQ(RunUtto("--threads " + std::to_string(threads) + " " + args(out)), 0)
                << what << " --threads " << threads;
            const std::map<std::string, std::string> files =
                Files(fs::path(out).parent_path() / fs::path(out).filename());
            ASSERT_FALSE(files.empty()) << what;
            if (reference.empty()) {
                reference = files;
                reference_out = out;
                continue;
            }
            ASSERT_EQ(files.size(), reference.size()) << what << " --threads " << threads;
            for (const auto& [rel, path] : files) {
                ASSERT_TRUE(reference.count(rel))
                    << what << ": " << rel << " only with --threads " << threads;
                const bool json = path.ends_with(".json");
                const std::string a = json ? NormalisedJson(reference.at(rel), reference_out)
                                           : testing::ReadBytes(reference.at(rel));
                const std::string b = json ? NormalisedJson(path, out) : testing::ReadBytes(path);
                EXPECT_TRUE(a == b)
                    << what << ": " << rel << " differs between --threads 1 and --threads "
                    << threads << " (run " << run << ")";
            }
        }
    }
};

TEST_F(CliDeterminism, SynthAndReconstructWithAndWithoutFragments) {
    const std::string synth = "synth --seed 7 --frames 30 --width 80 --height 60 --out ";
    ExpectSameOutputs("synth", [&](const std::string& out) { return synth + out; });
    ASSERT_EQ(RunUtto(synth + dir_.File("scan")), 0);
    std::string scene;
    for (const auto& e : fs::directory_iterator(dir_.File("scan"))) {
        if (e.is_directory()) scene = e.path().string();
    }
    const std::string rec = "reconstruct --input " + scene + " --voxel 0.04 ";
    ExpectSameOutputs("reconstruct-fragments", [&](const std::string& out) {
        return rec + "--fragment-frames 10 --out " + out;
    });
    ExpectSameOutputs("reconstruct-no-fragments",
                      [&](const std::string& out) { return rec + "--no-fragments --out " + out; });
}

TEST_F(CliDeterminism, RefineSegmentEval) {
    const testing::PlantedScene p = testing::MakePlantedScene(3000, 3, 16, 3);
    io::WritePly(dir_.File("s.ply"), p.scene);
    core::Scene gt = p.scene;
    std::vector<double> label;
    for (const int t : p.truth) label.push_back(t + 1);
    gt.scalars["label"] = label;
    io::WritePly(dir_.File("gt.ply"), gt);
    ASSERT_EQ(RunUtto("tta-plan --scene " + dir_.File("s.ply") + " --out " + dir_.File("plan") +
                      " --views 3"),
              0);
    for (int m = 0; m < 3; ++m) {
        io::WriteNpy(dir_.File("plan/view_" + std::to_string(m) + ".npy"),
                     testing::PlantedView(p, m, 0.4f, 0.3f, 1));
    }
    io::WriteNpy(dir_.File("t.npy"), p.prototypes);
    io::WriteTextAtomic(dir_.File("c.txt"), "wall\nfloor\ncabinet\n");
    const std::string refine = "refine --scene " + dir_.File("s.ply") + " --plan " +
                               dir_.File("plan/plan.json") + " --features '" +
                               dir_.File("plan/view_{m}.npy") + "' --text " + dir_.File("t.npy") +
                               " --classes " + dir_.File("c.txt") + " --out ";
    ExpectSameOutputs("refine", [&](const std::string& out) { return refine + out; });
    ExpectSameOutputs("segment", [&](const std::string& out) {
        return "segment --scene " + dir_.File("s.ply") + " --classes " + dir_.File("c.txt") +
               " --views 3 --out " + out;
    });
    ASSERT_EQ(RunUtto(refine + dir_.File("pred")), 0);
    ExpectSameOutputs(
        "eval",
        [&](const std::string& out) {
            return "eval --pred " + dir_.File("pred/labels.ply") + " --gt " + dir_.File("gt.ply") +
                   " --out " + out;
        },
        "metrics.json");
}

}  // namespace
}  // namespace utto

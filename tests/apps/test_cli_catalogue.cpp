// The utto binary on malformed input, command by command: truncated, empty, wrong magic, wrong
// dimensions or dtype, NaN/Inf, negative or huge counts, mismatched rows, unknown names,
// unreadable paths, an output that exists as a file or cannot be created, a disk that fills up
// (RLIMIT_FSIZE with SIGXFSZ ignored, so writes fail with EFBIG) and an interrupt (SIGINT and
// SIGTERM). Each case must exit 2 (an interrupt: 128 + the signal), print an error naming the file
// (or option) and the field, and leave nothing under OUT and no staging folder or temporary file.
// The test prints how many cases it tried per command.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include "../common/temp_dir.hpp"
#include "../support/planted.hpp"
#include "utto/io/atomic_file.hpp"
#include "utto/io/npy.hpp"
#include "utto/io/ply.hpp"
#include "utto/recon/io/png16.hpp"

namespace utto {
namespace {
namespace fs = std::filesystem;

constexpr int64_t kVertices = 600;
constexpr int kDim = 8;

struct Result {
    int code = -1;
    std::string log;
};

/// Runs `utto --quiet ARGS` through /bin/sh with SIGXFSZ ignored; `prefix` goes before the binary
/// (e.g. "prlimit --fsize=N").
Result RunUtto(const std::string& args, const std::string& log_path,
               const std::string& prefix = "") {
    const std::string cmd = "(trap '' XFSZ; exec " + prefix + " " + UTTO_BINARY +
                            " --quiet --threads 2 " + args + ") > '" + log_path + "' 2>&1";
    const int status = std::system(cmd.c_str());
    Result r;
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.log = testing::ReadBytes(log_path);
    return r;
}

/// Paths under `root` that a failed run must not leave behind.
std::vector<std::string> Leftovers(const fs::path& root) {
    std::vector<std::string> out;
    for (const auto& e : fs::recursive_directory_iterator(root)) {
        const std::string name = e.path().filename().string();
        if (name.find(".staging-") != std::string::npos || name.find(".tmp-") != std::string::npos)
            out.push_back(e.path().string());
    }
    return out;
}

std::string Npy(const std::string& descr, const std::string& shape, const std::string& body) {
    std::string header =
        "{'descr': '" + descr + "', 'fortran_order': False, 'shape': " + shape + ", }";
    while ((10 + header.size() + 1) % 64 != 0) header += ' ';
    header += '\n';
    std::string out = "\x93NUMPY";
    out += '\x01';
    out += '\x00';
    out += static_cast<char>(header.size() & 0xff);
    out += static_cast<char>(header.size() >> 8);
    return out + header + body;
}

std::string FloatBytes(int64_t count, float value) {
    std::string s(static_cast<size_t>(count) * 4, '\0');
    for (int64_t i = 0; i < count; ++i) std::memcpy(s.data() + i * 4, &value, 4);
    return s;
}

class CliCatalogue : public ::testing::Test {
  protected:
    static void SetUpTestSuite() {
        dir_ = new testing::TempDir();
        const testing::PlantedScene p = testing::MakePlantedScene(kVertices, 3, kDim, 5);
        io::WritePly(F("s.ply"), p.scene);
        core::Scene gt = p.scene;
        std::vector<double> label(static_cast<size_t>(kVertices));
        for (int64_t i = 0; i < kVertices; ++i)
            label[static_cast<size_t>(i)] = p.truth[static_cast<size_t>(i)] + 1;
        gt.scalars["label"] = label;
        io::WritePly(F("gt.ply"), gt);
        ASSERT_EQ(
            Utto("tta-plan --scene " + F("s.ply") + " --out " + F("plan") + " --views 2").code, 0);
        for (int m = 0; m < 2; ++m)
            io::WriteNpy(F("plan/view_" + std::to_string(m) + ".npy"),
                         testing::PlantedView(p, m, 0.4f, 0.3f, 1));
        io::WriteNpy(F("t.npy"), p.prototypes);
        io::WriteTextAtomic(F("c.txt"), "wall\nfloor\ncabinet\n");
        ASSERT_EQ(Utto(RefineArgs(F("plan/view_{m}.npy"), F("t.npy"), F("c.txt"),
                                  F("plan/plan.json"), F("s.ply")) +
                       " --out " + F("refined"))
                      .code,
                  0);
        ASSERT_EQ(
            Utto("tta-plan --scene " + F("s.ply") + " --out " + F("plan1") + " --views 1").code, 0);
        ASSERT_EQ(
            Utto("synth --out " + F("syn") + " --seed 3 --frames 6 --width 64 --height 48").code,
            0);
        for (const auto& e : fs::directory_iterator(F("syn"))) {
            if (e.is_directory()) scene_dir_ = e.path().string();
        }
        ASSERT_EQ(
            Utto("reconstruct --input " + scene_dir_ + " --out " + F("rec") + " --voxel 0.05").code,
            0);
        WriteBadFiles();
    }
    static void TearDownTestSuite() {
        std::string line = "cases tried per command:";
        int total = 0;
        for (const auto& [command, n] : counts_) {
            line += " " + command + " " + std::to_string(n) + ",";
            total += n;
        }
        std::printf("%s total %d\n", line.c_str(), total);
        delete dir_;
        dir_ = nullptr;
    }

    static std::string F(const std::string& name) { return dir_->File(name); }
    static Result Utto(const std::string& args, const std::string& prefix = "") {
        return RunUtto(args, F("log.txt"), prefix);
    }
    static std::string RefineArgs(const std::string& features, const std::string& text,
                                  const std::string& classes, const std::string& plan,
                                  const std::string& scene) {
        return "refine --scene " + scene + " --plan " + plan + " --features '" + features +
               "' --text " + text + " --classes " + classes + " --tau 10";
    }

    /// One case: `utto ARGS` exits 2, names every string of `mention`, and leaves no `out`.
    static void Expect(const std::string& command, const std::string& kind, const std::string& args,
                       const std::string& out, const std::vector<std::string>& mention,
                       const std::string& prefix = "") {
        ++counts_[command];
        const Result r = Utto(args, prefix);
        const std::string what = command + " / " + kind + ": utto " + args + "\n" + r.log;
        EXPECT_EQ(r.code, 2) << what;
        EXPECT_FALSE(r.log.empty()) << what;
        for (const std::string& m : mention)
            EXPECT_NE(r.log.find(m), std::string::npos) << "expected '" << m << "' in " << what;
        if (!out.empty()) {
            EXPECT_FALSE(fs::exists(out)) << what;
        }
        EXPECT_EQ(Leftovers(dir_->path()), std::vector<std::string>{}) << what;
        std::error_code ec;
        if (!out.empty()) fs::remove_all(out, ec);
    }

    /// The bad inputs shared by the commands (written once).
    static void WriteBadFiles() {
        fs::create_directories(F("bad"));
        const std::string good_ply = testing::ReadBytes(F("s.ply"));
        testing::WriteBytes(F("empty"), "");
        testing::WriteBytes(F("bad/trunc.ply"), good_ply.substr(0, good_ply.size() / 2));
        testing::WriteBytes(
            F("bad/magic.ply"),
            "plx\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n0\n");
        const std::string head = "ply\nformat ascii 1.0\nelement vertex ";
        const std::string xyz =
            "property float x\nproperty float y\nproperty float z\nend_header\n";
        testing::WriteBytes(F("bad/nan.ply"), head + "3\n" + xyz + "0 0 0\nnan 1 0\n0 inf 1\n");
        testing::WriteBytes(F("bad/huge.ply"), head + "99999999999999\n" + xyz + "0 0 0\n");
        testing::WriteBytes(F("bad/negative.ply"), head + "-3\n" + xyz);
        testing::WriteBytes(F("bad/noz.ply"),
                            head + "2\nproperty float x\nproperty float y\nend_header\n0 0\n1 1\n");
        testing::WriteBytes(
            F("bad/dtype.ply"),
            head +
                "1\nproperty float128 x\nproperty float y\nproperty float z\nend_header\n0 0 0\n");
        fs::create_directories(F("bad/folder.ply"));

        const std::string view = testing::ReadBytes(F("plan/view_0.npy"));
        testing::WriteBytes(F("bad/trunc.npy"), view.substr(0, view.size() - 100));
        testing::WriteBytes(F("bad/magic.npy"), "\x93NUMPX" + view.substr(6));
        testing::WriteBytes(F("bad/dims.npy"),
                            Npy("<f4", "(600, 8, 1)", FloatBytes(kVertices * kDim, 0.5f)));
        testing::WriteBytes(F("bad/dtype.npy"),
                            Npy("<c8", "(600, 8)", FloatBytes(2 * kVertices * kDim, 0.5f)));
        testing::WriteBytes(F("bad/nan.npy"),
                            Npy("<f4", "(600, 8)", FloatBytes(kVertices * kDim, std::nanf(""))));
        testing::WriteBytes(F("bad/inf.npy"),
                            Npy("<f4", "(600, 8)", FloatBytes(kVertices * kDim, INFINITY)));
        testing::WriteBytes(F("bad/rows.npy"),
                            Npy("<f4", "(599, 8)", FloatBytes(599 * kDim, 0.5f)));
        testing::WriteBytes(F("bad/huge.npy"),
                            Npy("<f4", "(1000000000000, 8)", FloatBytes(16, 0.5f)));
        testing::WriteBytes(F("bad/negative.npy"), Npy("<f4", "(-600, 8)", ""));
        testing::WriteBytes(F("bad/text4.npy"), Npy("<f4", "(4, 8)", FloatBytes(4 * kDim, 0.5f)));

        testing::WriteBytes(F("bad/classes4.txt"), "wall\nfloor\ncabinet\nbed\n");
        testing::WriteBytes(F("bad/comments.txt"), "# nothing\n\n");
        const std::string plan = testing::ReadBytes(F("plan/plan.json"));
        testing::WriteBytes(F("bad/trunc.json"), plan.substr(0, plan.size() / 2));
        testing::WriteBytes(F("bad/array.json"), "[1, 2, 3]");
        testing::WriteBytes(F("bad/noaug.json"), R"({"augmentations": []})");
        testing::WriteBytes(
            F("bad/crc.json"),
            R"({"augmentations": [{"matrix": [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}], "scene": {"crc32": 7}})");
        testing::WriteBytes(
            F("bad/verts.json"),
            R"({"augmentations": [{"matrix": [[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}], "vertices": 601})");
    }

    static testing::TempDir* dir_;
    static std::string scene_dir_;
    static std::map<std::string, int> counts_;
};

testing::TempDir* CliCatalogue::dir_ = nullptr;
std::string CliCatalogue::scene_dir_;
std::map<std::string, int> CliCatalogue::counts_;

/// The scene-PLY cases, for any command that reads a scene through `flag`.
struct PlyCase {
    const char* kind;
    const char* file;
    const char* field;
};
const std::vector<PlyCase> kPlyCases = {
    {"empty", "empty", ""},
    {"truncated", "bad/trunc.ply", "vertex"},
    {"wrong magic", "bad/magic.ply", "ply"},
    {"NaN/Inf", "bad/nan.ply", "vertex"},
    {"huge count", "bad/huge.ply", "element vertex"},
    {"negative count", "bad/negative.ply", "vertex"},
    {"wrong dimensions", "bad/noz.ply", "z"},
    {"wrong dtype", "bad/dtype.ply", "float128"},
    {"a folder", "bad/folder.ply", ""},
    {"missing", "bad/missing.ply", ""},
};

TEST_F(CliCatalogue, TtaPlan) {
    for (const PlyCase& c : kPlyCases) {
        Expect("tta-plan", c.kind, "tta-plan --scene " + F(c.file) + " --out " + F("o"), F("o"),
               {F(c.file), c.field});
    }
    const std::string ok = "tta-plan --scene " + F("s.ply");
    Expect("tta-plan", "zero views", ok + " --views 0 --out " + F("o"), F("o"), {"views"});
    Expect("tta-plan", "scale bounds", ok + " --scale-min 2 --scale-max 1 --out " + F("o"), F("o"),
           {"scale"});
    Expect("tta-plan", "out is a file", ok + " --out " + F("c.txt"), "", {F("c.txt"), "--out"});
    Expect("tta-plan", "out cannot be created", ok + " --out " + F("c.txt/o"), F("c.txt/o"),
           {"--out"});
    Expect("tta-plan", "disk full", ok + " --out " + F("o"), F("o"), {"write"},
           "prlimit --fsize=2000");
}

TEST_F(CliCatalogue, Refine) {
    const std::string views = F("plan/view_{m}.npy"), text = F("t.npy"), classes = F("c.txt"),
                      plan = F("plan/plan.json"), scene = F("s.ply");
    const std::string out = " --out " + F("o");
    for (const PlyCase& c : kPlyCases) {
        Expect("refine", std::string("scene ") + c.kind,
               RefineArgs(views, text, classes, plan, F(c.file)) + out, F("o"),
               {F(c.file), c.field});
    }
    struct NpyCase {
        const char* kind;
        const char* file;
        const char* field;
    };
    for (const NpyCase& c : std::vector<NpyCase>{{"empty", "empty", ""},
                                                 {"truncated", "bad/trunc.npy", ""},
                                                 {"wrong magic", "bad/magic.npy", "magic"},
                                                 {"wrong dimensions", "bad/dims.npy", "shape"},
                                                 {"wrong dtype", "bad/dtype.npy", "descr"},
                                                 {"NaN", "bad/nan.npy", "NaN"},
                                                 {"Inf", "bad/inf.npy", "Inf"},
                                                 {"mismatched rows", "bad/rows.npy", "rows"},
                                                 {"huge count", "bad/huge.npy", "shape"},
                                                 {"negative count", "bad/negative.npy", "shape"},
                                                 {"missing", "bad/missing.npy", ""}}) {
        Expect("refine", std::string("features ") + c.kind,
               RefineArgs(F(c.file), text, classes, F("plan1/plan.json"), scene) + out, F("o"),
               {F(c.file), c.field});
        if (std::string(c.kind) != "mismatched rows") {
            Expect("refine", std::string("text ") + c.kind,
                   RefineArgs(views, F(c.file), classes, plan, scene) + out, F("o"), {F(c.file)});
        }
    }
    Expect("refine", "text rows != classes",
           RefineArgs(views, F("bad/text4.npy"), classes, plan, scene) + out, F("o"),
           {F("bad/text4.npy")});
    Expect("refine", "classes mismatched rows",
           RefineArgs(views, text, F("bad/classes4.txt"), plan, scene) + out, F("o"),
           {F("bad/classes4.txt")});
    Expect("refine", "classes empty", RefineArgs(views, text, F("empty"), plan, scene) + out,
           F("o"), {F("empty")});
    Expect("refine", "classes only comments",
           RefineArgs(views, text, F("bad/comments.txt"), plan, scene) + out, F("o"),
           {F("bad/comments.txt")});
    for (const auto& [kind, file, field] :
         std::vector<std::tuple<const char*, const char*, const char*>>{
             {"plan empty", "empty", "json"},
             {"plan truncated", "bad/trunc.json", "json"},
             {"plan not an object", "bad/array.json", "augmentations"},
             {"plan no views", "bad/noaug.json", "augmentations"},
             {"plan wrong type", "bad/crc.json", "scene.crc32"},
             {"plan vertex count", "bad/verts.json", "vertices"},
             {"plan missing", "bad/missing.json", ""}}) {
        Expect("refine", kind, RefineArgs(views, text, classes, F(file), scene) + out, F("o"),
               {F(file), field});
    }
    Expect("refine", "negative lambda",
           RefineArgs(views, text, classes, plan, scene) + " --lambda-g -1" + out, F("o"),
           {"lambda"});
    Expect("refine", "out is a file",
           RefineArgs(views, text, classes, plan, scene) + " --out " + F("c.txt"), "",
           {F("c.txt"), "--out"});
    Expect("refine", "out cannot be created",
           RefineArgs(views, text, classes, plan, scene) + " --out " + F("c.txt/o"), "", {"--out"});
    Expect("refine", "disk full", RefineArgs(views, text, classes, plan, scene) + out, F("o"),
           {"write"}, "prlimit --fsize=20000");
}

TEST_F(CliCatalogue, SegmentAndPhi) {
    for (const PlyCase& c : kPlyCases) {
        Expect("segment", c.kind,
               "segment --scene " + F(c.file) + " --classes " + F("c.txt") + " --out " + F("o"),
               F("o"), {F(c.file), c.field});
        Expect("phi", c.kind, "phi --scene " + F(c.file) + " --out " + F("o.npy"), F("o.npy"),
               {F(c.file), c.field});
    }
    const std::string seg = "segment --scene " + F("s.ply") + " --out " + F("o");
    Expect("segment", "classes empty", seg + " --classes " + F("empty"), F("o"), {F("empty")});
    Expect("segment", "classes missing", seg + " --classes " + F("bad/missing.txt"), F("o"),
           {F("bad/missing.txt")});
    Expect("segment", "unknown class names (table encoder)",
           seg + " --classes sofa,xyzzy --text-encoder table:" + F("t.npy") + "," + F("c.txt"),
           F("o"), {"xyzzy"});
    Expect("segment", "zero views", seg + " --classes " + F("c.txt") + " --views 0", F("o"),
           {"views"});
    Expect("segment", "unknown backbone", seg + " --classes " + F("c.txt") + " --backbone nonsense",
           F("o"), {"backbone"});
    Expect("segment", "phi rows", seg + " --classes " + F("c.txt") + " --phi " + F("bad/rows.npy"),
           F("o"), {F("bad/rows.npy")});
    Expect("segment", "out is a file",
           "segment --scene " + F("s.ply") + " --classes " + F("c.txt") + " --out " + F("c.txt"),
           "", {F("c.txt"), "--out"});
    Expect("segment", "disk full", seg + " --classes " + F("c.txt"), F("o"), {"write"},
           "prlimit --fsize=20000");
    const std::string phi = "phi --scene " + F("s.ply") + " --out " + F("o.npy");
    Expect("phi", "zero views", phi + " --views 0", F("o.npy"), {"views"});
    Expect("phi", "negative width", phi + " --width -4", F("o.npy"), {"width"});
    Expect("phi", "unknown image encoder", phi + " --image-encoder nonsense", F("o.npy"),
           {"image"});
    Expect("phi", "out folder missing",
           "phi --scene " + F("s.ply") + " --out " + F("nowhere/o.npy"), "", {F("nowhere/o.npy")});
}

TEST_F(CliCatalogue, EvalAndEvalRecon) {
    const std::string pred = F("refined/labels.ply");
    const std::string out = " --out " + F("m.json");
    for (const PlyCase& c : kPlyCases) {
        Expect("eval", std::string("pred ") + c.kind,
               "eval --pred " + F(c.file) + " --gt " + F("gt.ply") + out, F("m.json"),
               {F(c.file), c.field});
        Expect("eval", std::string("gt ") + c.kind,
               "eval --pred " + pred + " --gt " + F(c.file) + out, F("m.json"),
               {F(c.file), c.field});
    }
    testing::WriteBytes(F("bad/ids.txt"), "1\n2\nchair\n");
    std::string range;
    for (int64_t i = 0; i < kVertices; ++i) range += i == 7 ? "999\n" : "1\n";
    testing::WriteBytes(F("bad/range.txt"), range);
    testing::WriteBytes(F("bad/short.txt"), "1\n2\n3\n");
    Expect("eval", "non-integer id",
           "eval --pred " + F("bad/ids.txt") + " --gt " + F("gt.ply") + out, F("m.json"),
           {F("bad/ids.txt"), "line 3"});
    Expect("eval", "id out of range",
           "eval --pred " + F("bad/range.txt") + " --gt " + F("gt.ply") + out, F("m.json"),
           {F("bad/range.txt"), "999"});
    Expect("eval", "mismatched rows",
           "eval --pred " + F("bad/short.txt") + " --gt " + F("gt.ply") + out, F("m.json"),
           {F("bad/short.txt")});
    Expect("eval", "unknown label set",
           "eval --pred " + pred + " --gt " + F("gt.ply") + " --labelset nonsense" + out,
           F("m.json"), {"nonsense"});
    Expect("eval", "unknown convention",
           "eval --pred " + pred + " --gt " + F("gt.ply") + " --convention x" + out, F("m.json"),
           {"convention"});
    Expect("eval", "negative distance cap",
           "eval --pred " + pred + " --gt " + F("gt.ply") + " --max-dist -1" + out, F("m.json"),
           {"max_dist"});
    Expect("eval", "run record truncated",
           "eval --pred " + pred + " --gt " + F("gt.ply") + " --run " + F("bad/trunc.json") + out,
           F("m.json"), {F("bad/trunc.json")});
    // A missing parent folder of --out is created (as every command does); one that is a file
    // cannot be.
    Expect("eval", "out folder is a file",
           "eval --pred " + pred + " --gt " + F("gt.ply") + " --out " + F("gt.ply/m.json"), "",
           {F("gt.ply/m.json")});
    Expect("eval", "disk full", "eval --pred " + pred + " --gt " + F("gt.ply") + out, F("m.json"),
           {"write"}, "prlimit --fsize=100");

    const std::string mesh = F("rec/mesh.ply");
    for (const PlyCase& c : kPlyCases) {
        Expect("eval-recon", std::string("mesh ") + c.kind,
               "eval-recon --mesh " + F(c.file) + " --ref " + mesh, "", {F(c.file), c.field});
    }
    std::string record = testing::ReadBytes(F("rec/run.json"));
    testing::WriteBytes(F("bad/rigid.json"),
                        R"({"tool": "utto", "tracking": {}, "mesh": {"vertices": 1},
        "ground_truth": {"alignment_matrix": [[2,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}})");
    testing::WriteBytes(F("bad/matrix.json"),
                        R"({"tool": "utto", "tracking": {}, "mesh": {"vertices": 1},
        "ground_truth": {"alignment_matrix": [[1,0,0],[0,1,0],[0,0,1]]}})");
    testing::WriteBytes(F("bad/string.json"),
                        R"({"tool": "utto", "tracking": {}, "mesh": {"vertices": 1},
        "ground_truth": {"alignment_matrix": [["a",0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}})");
    for (const auto& [kind, file, field] :
         std::vector<std::tuple<const char*, const char*, const char*>>{
             {"run record empty", "empty", "json"},
             {"run record truncated", "bad/trunc.json", "json"},
             {"run record not rigid", "bad/rigid.json", "alignment_matrix"},
             {"run record 3x3", "bad/matrix.json", "alignment_matrix"},
             {"run record wrong type", "bad/string.json", "alignment_matrix"},
             {"run record missing", "bad/missing.json", "file"}}) {
        Expect("eval-recon", kind,
               "eval-recon --mesh " + mesh + " --ref " + mesh + " --align run --run " + F(file), "",
               {F(file), field});
    }
    Expect("eval-recon", "json out folder is a file",
           "eval-recon --mesh " + mesh + " --ref " + mesh + " --json " + F("gt.ply/r.json"), "",
           {F("gt.ply/r.json")});
    Expect("eval-recon", "negative spacing",
           "eval-recon --mesh " + mesh + " --ref " + mesh + " --spacing -1", "", {"spacing"});
}

TEST_F(CliCatalogue, ReconstructAndSynth) {
    const std::string out = " --out " + F("o");
    Expect("reconstruct", "missing input", "reconstruct --input " + F("bad/missing") + out, F("o"),
           {F("bad/missing")});
    fs::create_directories(F("bad/emptydir"));
    Expect("reconstruct", "empty folder", "reconstruct --input " + F("bad/emptydir") + out, F("o"),
           {F("bad/emptydir")});
    // A copy of the synthetic scene with one kind of damage each.
    auto damaged = [&](const std::string& name) {
        const std::string d = F("bad/" + name);
        fs::remove_all(d);
        fs::copy(scene_dir_, d, fs::copy_options::recursive);
        return d;
    };
    std::string first_depth;
    for (const auto& e : fs::directory_iterator(scene_dir_ + "/depth")) {
        if (first_depth.empty() || e.path().string() < first_depth) first_depth = e.path().string();
    }
    const std::string depth_name = fs::path(first_depth).filename().string();
    const std::string png = testing::ReadBytes(first_depth);
    {
        const std::string d = damaged("trunc_png");
        testing::WriteBytes(d + "/depth/" + depth_name, png.substr(0, png.size() / 2));
        Expect("reconstruct", "truncated depth PNG", "reconstruct --input " + d + out, F("o"),
               {depth_name, "depth"});
    }
    {
        const std::string d = damaged("magic_png");
        testing::WriteBytes(d + "/depth/" + depth_name, "GIF89a" + png.substr(6));
        Expect("reconstruct", "depth not a PNG", "reconstruct --input " + d + out, F("o"),
               {depth_name, "PNG"});
    }
    {
        const std::string d = damaged("empty_png");
        testing::WriteBytes(d + "/depth/" + depth_name, "");
        Expect("reconstruct", "empty depth PNG", "reconstruct --input " + d + out, F("o"),
               {depth_name});
    }
    {
        const std::string d = damaged("intrinsics");
        testing::WriteBytes(d + "/intrinsic/intrinsic_depth.txt", "577 0 nope\n");
        Expect("reconstruct", "intrinsics malformed", "reconstruct --input " + d + out, F("o"),
               {"intrinsic_depth.txt"});
    }
    {
        testing::WriteBytes(F("bad/v5.sens"),
                            std::string("\x05\0\0\0", 4) + std::string(200, '\0'));
        Expect("reconstruct", ".sens wrong version",
               "reconstruct --input " + F("bad/v5.sens") + out, F("o"),
               {F("bad/v5.sens"), "version"});
        testing::WriteBytes(F("bad/trunc.sens"),
                            std::string("\x04\0\0\0", 4) + std::string(20, '\0'));
        Expect("reconstruct", ".sens truncated", "reconstruct --input " + F("bad/trunc.sens") + out,
               F("o"), {F("bad/trunc.sens"), "truncated"});
    }
    const std::string rec = "reconstruct --input " + scene_dir_;
    Expect("reconstruct", "zero voxel", rec + " --voxel 0" + out, F("o"), {"voxel"});
    Expect("reconstruct", "NaN voxel", rec + " --voxel nan" + out, F("o"), {"voxel"});
    Expect("reconstruct", "negative depth scale", rec + " --depth-scale -1000" + out, F("o"),
           {"depth"});
    Expect("reconstruct", "negative frame count", rec + " --frames -3" + out, F("o"), {"frames"});
    Expect("reconstruct", "unknown format", rec + " --format nonsense" + out, F("o"), {"nonsense"});
    Expect("reconstruct", "intrinsics count", rec + " --intrinsics 1,2,3" + out, F("o"),
           {"intrinsics"});
    Expect("reconstruct", "out is a file", rec + " --out " + F("c.txt"), "", {F("c.txt"), "--out"});
    Expect("reconstruct", "disk full", rec + out, F("o"), {"write"}, "prlimit --fsize=3000");

    const std::string syn = "synth --seed 1 --width 64 --height 48";
    Expect("synth", "zero frames", syn + " --frames 0" + out, F("o"), {"frames"});
    Expect("synth", "negative frames", syn + " --frames -2" + out, F("o"), {"frames"});
    Expect("synth", "negative width", "synth --seed 1 --width -64 --height 48" + out, F("o"),
           {"width"});
    Expect("synth", "huge count", "synth --first-seed 0 --count 1000000000" + out, F("o"),
           {"count"});
    Expect("synth", "unknown room type", syn + " --room-type castle" + out, F("o"), {"castle"});
    Expect("synth", "unknown generator", syn + " --generator 3" + out, F("o"), {"generator"});
    Expect("synth", "vertex spacing too fine", syn + " --max-edge 0.001" + out, F("o"),
           {"max-edge"});
    Expect("synth", "out is a file", syn + " --frames 2 --out " + F("c.txt"), "",
           {F("c.txt"), "--out"});
    Expect("synth", "out cannot be created", syn + " --frames 2 --out " + F("c.txt/o"), "",
           {"--out"});
    Expect("synth", "disk full", syn + " --frames 4" + out, F("o"), {"write"},
           "prlimit --fsize=4000");
}

TEST_F(CliCatalogue, Fuse2d) {
    // Label maps (class 0 everywhere) for every frame of the synthetic scene.
    const std::string scene =
        scene_dir_ + "/" + fs::path(scene_dir_).filename().string() + "_gt.ply";
    int frames = 0;
    for (const auto& e : fs::directory_iterator(scene_dir_ + "/depth"))
        frames += e.is_regular_file();
    fs::create_directories(F("maps"));
    recon::io::Image16 zero;
    zero.width = 32;
    zero.height = 24;
    zero.pixels.assign(32 * 24, 0);
    for (int f = 0; f < frames; ++f)
        recon::io::WritePng16(F("maps/" + std::to_string(f) + ".png"), zero);
    const std::string base =
        "fuse2d --frames " + scene_dir_ + " --classes wall,floor --out " + F("o");
    const std::string maps = " --pixel-labels " + F("maps/{n}.png");
    ASSERT_EQ(Utto(base + " --scene " + scene + maps).code, 0);  // the good case runs
    fs::remove_all(F("o"));
    for (const PlyCase& c : kPlyCases)
        Expect("fuse2d", std::string("scene ") + c.kind, base + " --scene " + F(c.file) + maps,
               F("o"), {F(c.file), c.field});
    const std::string good = base + " --scene " + scene;
    Expect("fuse2d", "missing frames",
           "fuse2d --frames " + F("bad/missing") + " --scene " + scene + maps + " --out " + F("o"),
           F("o"), {F("bad/missing")});
    Expect("fuse2d", "no 2D input", good, F("o"), {"--pixel-labels"});
    Expect("fuse2d", "both 2D inputs", good + maps + " --pixel-features " + F("f/{n}.npy"), F("o"),
           {"--pixel-features"});
    Expect("fuse2d", "pattern without {n}", good + " --pixel-labels " + F("maps/0.png"), F("o"),
           {"{n}"});
    fs::copy(F("maps"), F("bad/maps_holed"));
    fs::remove(F("bad/maps_holed/1.png"));
    Expect("fuse2d", "a frame without its 2D file",
           good + " --pixel-labels " + F("bad/maps_holed/{n}.png"), F("o"),
           {F("bad/maps_holed/1.png")});
    // The depth PNGs as label maps: millimetres, far beyond two classes.
    Expect("fuse2d", "labels beyond the classes",
           good + " --pixel-labels " + scene_dir_ + "/depth/{n}.png", F("o"),
           {"beyond the 2 classes"});
    Expect("fuse2d", "resolution unlike the maps", good + maps + " --resolution 64x48", F("o"),
           {"expected 64x48"});
    Expect("fuse2d", "malformed resolution", good + maps + " --resolution 64by48", F("o"),
           {"--resolution"});
    Expect("fuse2d", "border too wide", good + maps + " --border 12", F("o"), {"--border"});
    Expect("fuse2d", "depth tolerance 0", good + maps + " --depth-tolerance 0", F("o"),
           {"--depth-tolerance"});
    Expect("fuse2d", "every 0", good + maps + " --every 0", F("o"), {"--every"});
    fs::create_directories(F("bad/feat"));
    for (int f = 0; f < frames; ++f)
        testing::WriteBytes(F("bad/feat/" + std::to_string(f) + ".npy"),
                            Npy("<f4", "(24, 32, 3)", FloatBytes(24 * 32 * 3, 0.5f)));
    Expect("fuse2d", "features of another dimension",
           good + " --pixel-features " + F("bad/feat/{n}.npy"), F("o"),
           {"shape", "d of the text encoder"});
    Expect("fuse2d", "trajectory missing", good + maps + " --trajectory " + F("bad/missing.txt"),
           F("o"), {F("bad/missing.txt")});
    Expect("fuse2d", "out is a file",
           "fuse2d --frames " + scene_dir_ + " --scene " + scene + maps + " --out " + F("c.txt"),
           "", {F("c.txt"), "--out"});
}

TEST_F(CliCatalogue, TableRunTrainEncode) {
    Expect("table", "missing run folder", "table " + F("bad/missing"), "", {F("bad/missing")});
    fs::create_directories(F("bad/norun"));
    Expect("table", "folder without records", "table " + F("bad/norun"), "", {F("bad/norun")});
    Expect("table", "unknown convention", "table " + F("bad/norun") + " --convention x", "",
           {"convention"});
    const std::string run = "run --dataset synthrooms --root " + F("syn") + " --out " + F("o");
    Expect("run", "missing root",
           "run --methods backbone --dataset synthrooms --root " + F("bad/missing") + " --out " +
               F("o"),
           F("o"), {F("bad/missing")});
    Expect("run", "unknown dataset",
           "run --methods backbone --dataset nonsense --root " + F("syn") + " --out " + F("o"),
           F("o"), {"nonsense"});
    Expect("run", "unknown method", run + " --methods nonsense", F("o"), {"nonsense"});
    const std::string run_backbone = run + " --methods backbone";
    Expect("run", "unknown label set", run_backbone + " --labelsets nonsense", F("o"),
           {"nonsense"});
    Expect("run", "split file missing", run_backbone + " --split-file " + F("bad/missing.txt"),
           F("o"), {F("bad/missing.txt")});
    Expect("run", "split file empty", run_backbone + " --split-file " + F("empty"), F("o"),
           {F("empty")});
    Expect(
        "run", "out is a file",
        "run --methods backbone --dataset synthrooms --root " + F("syn") + " --out " + F("c.txt"),
        "", {F("c.txt")});
    const std::string train = "train-backbone --out " + F("o.bin");
    Expect("train-backbone", "zero scenes", train + " --scenes 0", F("o.bin"), {"scenes"});
    Expect("train-backbone", "negative epochs", train + " --epochs -1", F("o.bin"), {"epochs"});
    Expect("train-backbone", "huge logit scale", train + " --logit-scale 1e9", F("o.bin"),
           {"logit"});
    Expect("train-backbone", "out folder missing",
           "train-backbone --scenes 1 --epochs 1 --out " + F("nowhere/o.bin"), "",
           {F("nowhere/o.bin")});
    const std::string enc = "encode-text --out " + F("o.npy");
    Expect("encode-text", "classes empty", enc + " --classes " + F("empty"), F("o.npy"),
           {F("empty")});
    Expect("encode-text", "classes missing", enc + " --classes " + F("bad/missing.txt"), F("o.npy"),
           {F("bad/missing.txt")});
    Expect("encode-text", "unknown text encoder", enc + " --classes sofa --text-encoder nonsense",
           F("o.npy"), {"nonsense"});
    Expect("encode-text", "unknown class names (table encoder)",
           enc + " --classes sofa,xyzzy --text-encoder table:" + F("t.npy") + "," + F("c.txt"),
           F("o.npy"), {"xyzzy"});
    Expect("encode-text", "table rows != names",
           enc + " --classes wall --text-encoder table:" + F("bad/text4.npy") + "," + F("c.txt"),
           F("o.npy"), {F("bad/text4.npy")});
    Expect("encode-text", "templates empty", enc + " --classes sofa --templates " + F("empty"),
           F("o.npy"), {F("empty")});
    Expect("encode-text", "CLIP vocabulary corrupt",
           enc + " --classes sofa --text-encoder clip:" + F("bad/missing.pt") + " --clip-vocab " +
               F("bad/trunc.npy"),
           F("o.npy"), {"bad/"});
    Expect("encode-text", "out folder missing",
           "encode-text --classes sofa --out " + F("nowhere/o.npy"), "", {F("nowhere/o.npy")});
}

/// SIGINT and SIGTERM in the middle of a long command: exit 128 + signal, nothing under OUT.
TEST_F(CliCatalogue, InterruptLeavesNoOutput) {
    for (const int sig : {SIGINT, SIGTERM}) {
        for (const std::string& args :
             {std::string("synth --seed 2 --frames 400 --width 160 --height 120 --out ") + F("o"),
              "reconstruct --input " + scene_dir_ + " --voxel 0.01 --out " + F("o")}) {
            ++counts_[args.substr(0, args.find(' '))];
            const pid_t pid = fork();
            ASSERT_GE(pid, 0);
            if (pid == 0) {
                const std::string cmd = std::string("exec ") + UTTO_BINARY + " --quiet " + args +
                                        " > " + F("log.txt") + " 2>&1";
                execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
                _exit(127);
            }
            // Wait until the staging folder exists (the command has started writing), then signal.
            // Up to 60 s: on a loaded machine a reconstruction can take over 10 s to get there.
            bool started = false;
            for (int i = 0; i < 2400 && !started; ++i) {
                std::this_thread::sleep_for(std::chrono::milliseconds(25));
                started = !Leftovers(dir_->path()).empty();
            }
            kill(pid, sig);
            int status = 0;
            waitpid(pid, &status, 0);
            const std::string what =
                args + " / signal " + std::to_string(sig) + "\n" + testing::ReadBytes(F("log.txt"));
            EXPECT_TRUE(started) << what;
            EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 128 + sig) << what;
            EXPECT_FALSE(fs::exists(F("o"))) << what;
            EXPECT_EQ(Leftovers(dir_->path()), std::vector<std::string>{}) << what;
            fs::remove_all(F("o"));
        }
    }
}

}  // namespace
}  // namespace utto

#include <gtest/gtest.h>

#include <chrono>

#include "../common/temp_dir.hpp"
#include "python_helper.hpp"
#include "utto/core/error.hpp"
#include "utto/models/command_backbone.hpp"
#include "utto/models/subprocess.hpp"

namespace utto::models {
namespace {

// A real external backbone: parses the binary PLY header, reads the vertices with numpy and writes
// [x, y, z, nx + ny + nz, V] per vertex; refuses input that carries colour. argv[3] selects a
// fault.
constexpr const char* kProgram = R"PY(
import sys, numpy as np
src, dst = sys.argv[1], sys.argv[2]
mode = sys.argv[3] if len(sys.argv) > 3 else "ok"
data = open(src, "rb").read()
end = data.index(b"end_header\n") + len(b"end_header\n")
header = data[:end].decode().split("\n")
assert header[1] == "format binary_little_endian 1.0", header[1]
types = {"float": "<f4", "double": "<f8", "int": "<i4", "uchar": "u1"}
n, props, in_vertex = 0, [], False
for line in header:
    w = line.split()
    if w[:2] == ["element", "vertex"]:
        n, in_vertex = int(w[2]), True
    elif w and w[0] == "element":
        in_vertex = False
    elif w and w[0] == "property" and in_vertex:
        props.append((w[2], types[w[1]]))
names = [p[0] for p in props]
if "red" in names:
    sys.exit(5)
v = np.frombuffer(data[end:], dtype=np.dtype(props), count=n)
out = np.stack([v["x"], v["y"], v["z"], v["nx"] + v["ny"] + v["nz"], np.full(n, n, np.float32)], axis=1)
if mode == "short":
    out = out[:-1]
if mode == "nan":
    out[n // 2, 1] = np.nan
if mode == "3d":
    out = out[None]
np.save(dst, out.astype(np.float32))
)PY";

class CommandBackboneTest : public ::testing::Test {
  protected:
    void SetUp() override {
        program_ = dir_.File("backbone.py");
        testing::WriteBytes(program_, kProgram);
        positions_.resize(50, 3);
        normals_.resize(50, 3);
        for (int i = 0; i < 50; ++i) {
            positions_.row(i) << 0.1f * static_cast<float>(i), -0.5f * static_cast<float>(i), 2.0f;
            normals_.row(i) << 0.0f, 0.6f, 0.8f;
        }
    }
    std::string Cmd(const std::string& mode) const {
        return std::string(testing::kPython) + " " + program_ + " {in} {out} " + mode;
    }
    std::string ErrorOf(const std::string& command, double timeout_s = 60.0) const {
        try {
            (void)CommandBackbone(command, timeout_s).Embed(positions_, normals_);
        } catch (const core::Error& e) {
            return e.what();
        }
        return "";
    }
    testing::TempDir dir_;
    std::string program_;
    core::Points3f positions_, normals_;
};

TEST_F(CommandBackboneTest, RunsARealProgramAndReadsItsNpy) {
    const CommandBackbone backbone(Cmd("ok"), 60.0);
    const core::MatrixXfR e = backbone.Embed(positions_, normals_);
    ASSERT_EQ(e.rows(), 50);
    ASSERT_EQ(e.cols(), 5);
    EXPECT_EQ(core::MatrixXfR(e.leftCols(3)), core::MatrixXfR(positions_));
    EXPECT_NEAR(e(7, 3), 1.4f, 1e-6f);
    EXPECT_EQ(e(0, 4), 50.0f);
    // also through the factory, with the quotes a shell user would type
    const auto made = MakeBackbone("cmd:'" + Cmd("ok") + "'");
    EXPECT_EQ(made->Embed(positions_, normals_), e);
}

TEST_F(CommandBackboneTest, BadOutputsAreErrorsNamingTheCommand) {
    std::string err = ErrorOf(Cmd("short"));
    EXPECT_NE(err.find("49 rows for 50 vertices"), std::string::npos) << err;
    EXPECT_NE(err.find(program_), std::string::npos) << err;
    err = ErrorOf(Cmd("nan"));
    EXPECT_NE(err.find("non-finite value (NaN or inf) in row 25"), std::string::npos) << err;
    err = ErrorOf(Cmd("3d"));
    EXPECT_NE(err.find("3 dimensions"), std::string::npos) << err;
    err = ErrorOf("true {in} {out}");
    EXPECT_NE(err.find("wrote no {out} file"), std::string::npos) << err;
    err = ErrorOf("echo garbage > {out}; true {in}");
    EXPECT_NE(err.find("wrote a bad {out} file"), std::string::npos) << err;
}

TEST_F(CommandBackboneTest, NonZeroExitQuotesTheOutputTail) {
    const std::string err = ErrorOf("echo 'model weights missing' >&2; exit 3 # {in} {out}");
    EXPECT_NE(err.find("exited with status 3"), std::string::npos) << err;
    EXPECT_NE(err.find("model weights missing"), std::string::npos) << err;
    const std::string missing = ErrorOf("/nonexistent/program {in} {out}");
    EXPECT_NE(missing.find("exited with status 127"), std::string::npos) << missing;
}

TEST_F(CommandBackboneTest, TimeoutKillsTheProgram) {
    const auto start = std::chrono::steady_clock::now();
    const std::string err = ErrorOf("sleep 30 # {in} {out}", 0.5);
    const double s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    EXPECT_NE(err.find("timed out after 1 s"), std::string::npos) << err;
    EXPECT_LT(s, 10.0);  // killed, not waited for
}

TEST_F(CommandBackboneTest, BadConfigurations) {
    EXPECT_THROW(CommandBackbone("prog {in}", 10.0), core::ConfigError);
    EXPECT_THROW(CommandBackbone("prog {in} {out}", 0.0), core::ConfigError);
    EXPECT_THROW((void)MakeBackbone("nosuch:thing"), core::ConfigError);
    BackboneOptions o;
    o.timeout_s = -1;
    EXPECT_THROW((void)MakeBackbone("cmd:prog {in} {out}", o), core::ConfigError);
    const core::Points3f no_normals(50, 3);
    EXPECT_THROW((void)CommandBackbone(Cmd("ok"), 10.0).Embed(positions_, core::Points3f()),
                 core::Error);
}

TEST(Subprocess, QuotingAndResults) {
    EXPECT_EQ(ShellQuote("/tmp/a-b_c.ply"), "/tmp/a-b_c.ply");
    EXPECT_EQ(ShellQuote("a b'c"), "'a b'\\''c'");
    const CommandResult r = RunShellCommand("printf 'x%.0s' $(seq 1 6000); exit 4", 30.0, 100);
    EXPECT_EQ(r.exit_code, 4);
    EXPECT_EQ(r.output_tail, std::string(100, 'x'));
    const CommandResult k = RunShellCommand("kill -9 $$", 30.0);
    EXPECT_EQ(k.signal, 9);
    EXPECT_FALSE(k.Ok());
}

}  // namespace
}  // namespace utto::models

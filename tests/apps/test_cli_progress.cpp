// Progress of `utto reconstruct` on the 300-frame SynthRooms scan (at 160 x 120 pixels, so that it
// runs in seconds): periodic lines in a log (stderr a file), an updating line under a
// pseudo-terminal (`script`), for tracking, fragment registration and re-integration, and
// nothing with --quiet.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include "../common/temp_dir.hpp"

namespace utto {
namespace {

int Shell(const std::string& cmd) {
    const int status = std::system(cmd.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

int Count(const std::string& s, const std::string& what) {
    int n = 0;
    for (size_t at = s.find(what); at != std::string::npos; at = s.find(what, at + what.size()))
        ++n;
    return n;
}

class CliProgress : public ::testing::Test {
  protected:
    static void SetUpTestSuite() {
        dir_ = new testing::TempDir();
        const std::string cmd =
            std::string(UTTO_BINARY) +
            " --quiet synth --seed 3 --frames 300 --width 160 --height 120 --out " +
            dir_->File("synth") + " > " + dir_->File("synth.log") + " 2>&1";
        ASSERT_EQ(Shell(cmd), 0) << testing::ReadBytes(dir_->File("synth.log"));
    }
    static void TearDownTestSuite() {
        delete dir_;
        dir_ = nullptr;
    }
    static std::string Reconstruct(const std::string& out, const std::string& flags = "") {
        return std::string(UTTO_BINARY) + flags + " reconstruct --input " +
               dir_->File("synth/synth_000003") + " --out " + dir_->File(out);
    }
    static testing::TempDir* dir_;
};
testing::TempDir* CliProgress::dir_ = nullptr;

TEST_F(CliProgress, LogGetsPeriodicLines) {
    ASSERT_EQ(Shell(Reconstruct("log") + " 2> " + dir_->File("log.txt") + " > /dev/null"), 0);
    const std::string log = testing::ReadBytes(dir_->File("log.txt"));
    EXPECT_EQ(Count(log, "\r"), 0) << log;
    // One line per tenth of the 300 frames: 30/300, 60/300, ..., 300/300 (and 1/300 first), and
    // more only when a tenth takes over 30 s.
    EXPECT_GE(Count(log, "reconstruct: frames "), 11) << log;
    EXPECT_NE(log.find("reconstruct: frames 1/300 (0%)"), std::string::npos) << log;
    EXPECT_NE(log.find("reconstruct: frames 150/300 (50%)"), std::string::npos) << log;
    EXPECT_NE(log.find("reconstruct: frames 300/300 (100%)"), std::string::npos) << log;
    EXPECT_NE(log.find("frames/s"), std::string::npos) << log;
    EXPECT_NE(log.find(" left"), std::string::npos) << "the time left is estimated\n" << log;
    // The back-end: three fragments of 100 frames registered, then every frame fused again.
    EXPECT_NE(log.find("reconstruct registration: fragments 0/3 (0%)"), std::string::npos) << log;
    EXPECT_NE(log.find("reconstruct registration: fragments 3/3 (100%)"), std::string::npos) << log;
    EXPECT_NE(log.find("reconstruct reintegration: frames 300/300 (100%)"), std::string::npos)
        << log;
    EXPECT_LT(log.find("reconstruct: frames 300/300"), log.find("reconstruct registration")) << log;
}

TEST_F(CliProgress, TerminalGetsOneUpdatingLine) {
    // `script` gives the command a pseudo-terminal and copies what it writes to the typescript.
    const std::string cmd =
        "script -qfec '" + Reconstruct("tty") + "' " + dir_->File("typescript") + " > /dev/null";
    ASSERT_EQ(Shell(cmd), 0);
    const std::string t = testing::ReadBytes(dir_->File("typescript"));
    EXPECT_GE(Count(t, "\rreconstruct: frames "), 2) << t;
    EXPECT_NE(t.find("\rreconstruct: frames 300/300 (100%)"), std::string::npos) << t;
    EXPECT_NE(t.find("\rreconstruct reintegration: frames 300/300 (100%)"), std::string::npos) << t;
    EXPECT_NE(t.find("\x1b[K"), std::string::npos)
        << "the line is erased to its end on each update";
    EXPECT_EQ(Count(t, "reconstruct: frames 150/300 (50%)\r\n"), 0)
        << "intermediate states are not separate lines";
}

TEST_F(CliProgress, QuietPrintsNothing) {
    ASSERT_EQ(
        Shell(Reconstruct("quiet", " --quiet") + " --frames 0:20 2> " + dir_->File("quiet.txt")),
        0);
    EXPECT_EQ(testing::ReadBytes(dir_->File("quiet.txt")), "");
    ASSERT_EQ(Shell("script -qfec '" + Reconstruct("quiet_tty", " --quiet") + " --frames 0:20' " +
                    dir_->File("quiet.ts") + " > /dev/null"),
              0);
    EXPECT_EQ(testing::ReadBytes(dir_->File("quiet.ts")).find("reconstruct:"), std::string::npos);
}

TEST(CliTrainBackboneProgress, LogGetsScenesAndSteps) {
    testing::TempDir dir;
    const std::string cmd = std::string(UTTO_BINARY) +
                            " train-backbone --scenes 2 --epochs 2 --samples-per-scene 300 --out " +
                            dir.File("weights.bin") + " 2> " + dir.File("log.txt") + " > /dev/null";
    ASSERT_EQ(Shell(cmd), 0) << testing::ReadBytes(dir.File("log.txt"));
    const std::string log = testing::ReadBytes(dir.File("log.txt"));
    EXPECT_NE(log.find("train-backbone data: scenes 1/2 (50%)"), std::string::npos) << log;
    EXPECT_NE(log.find("train-backbone data: scenes 2/2 (100%)"), std::string::npos) << log;
    // 600 samples in minibatches of 256: 3 steps an epoch, 6 in all.
    EXPECT_NE(log.find("train-backbone: steps 6/6 (100%)"), std::string::npos) << log;
    EXPECT_LT(log.find("train-backbone data: scenes 2/2"), log.find("train-backbone: steps"))
        << log;
}

}  // namespace
}  // namespace utto

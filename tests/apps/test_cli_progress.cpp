// Progress of `utto reconstruct` on a small SynthRooms scan: periodic lines in a log (stderr a
// file), an updating line under a pseudo-terminal (`script`), nothing with --quiet.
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
            " --quiet synth --seed 3 --frames 20 --width 160 --height 120 --out " +
            dir_->File("synth") + " > " + dir_->File("synth.log") + " 2>&1";
        ASSERT_EQ(Shell(cmd), 0) << testing::ReadBytes(dir_->File("synth.log"));
    }
    static void TearDownTestSuite() {
        delete dir_;
        dir_ = nullptr;
    }
    static std::string Reconstruct(const std::string& out, const std::string& flags = "") {
        return std::string(UTTO_BINARY) + flags + " reconstruct --input " +
               dir_->File("synth/synth_000003") + " --no-fragments --out " + dir_->File(out);
    }
    static testing::TempDir* dir_;
};
testing::TempDir* CliProgress::dir_ = nullptr;

TEST_F(CliProgress, LogGetsPeriodicLines) {
    ASSERT_EQ(Shell(Reconstruct("log") + " 2> " + dir_->File("log.txt") + " > /dev/null"), 0);
    const std::string log = testing::ReadBytes(dir_->File("log.txt"));
    EXPECT_EQ(Count(log, "\r"), 0) << log;
    // One line per tenth of the 20 frames: 2/20, 4/20, ..., 20/20 (and 1/20 first).
    EXPECT_EQ(Count(log, "reconstruct: frames "), 11) << log;
    EXPECT_NE(log.find("reconstruct: frames 10/20 (50%)"), std::string::npos) << log;
    EXPECT_NE(log.find("reconstruct: frames 20/20 (100%)"), std::string::npos) << log;
    EXPECT_NE(log.find("frames/s"), std::string::npos) << log;
}

TEST_F(CliProgress, TerminalGetsOneUpdatingLine) {
    // `script` gives the command a pseudo-terminal and copies what it writes to the typescript.
    const std::string cmd =
        "script -qfec '" + Reconstruct("tty") + "' " + dir_->File("typescript") + " > /dev/null";
    ASSERT_EQ(Shell(cmd), 0);
    const std::string t = testing::ReadBytes(dir_->File("typescript"));
    EXPECT_GE(Count(t, "\rreconstruct: frames "), 2) << t;
    EXPECT_NE(t.find("\rreconstruct: frames 20/20 (100%)"), std::string::npos) << t;
    EXPECT_NE(t.find("\x1b[K"), std::string::npos)
        << "the line is erased to its end on each update";
    EXPECT_EQ(Count(t, "reconstruct: frames 10/20 (50%)\r\n"), 0)
        << "intermediate states are not separate lines";
}

TEST_F(CliProgress, QuietPrintsNothing) {
    ASSERT_EQ(Shell(Reconstruct("quiet", " --quiet") + " 2> " + dir_->File("quiet.txt")), 0);
    EXPECT_EQ(testing::ReadBytes(dir_->File("quiet.txt")), "");
    ASSERT_EQ(Shell("script -qfec '" + Reconstruct("quiet_tty", " --quiet") + "' " +
                    dir_->File("quiet.ts") + " > /dev/null"),
              0);
    EXPECT_EQ(testing::ReadBytes(dir_->File("quiet.ts")).find("reconstruct:"), std::string::npos);
}

}  // namespace
}  // namespace utto

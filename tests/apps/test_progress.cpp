// The progress reporter: line counts in log mode, the updating line on a terminal, nothing quiet.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "progress.hpp"

namespace utto::app {
namespace {

std::string Drive(ProgressMode mode, int total) {
    std::FILE* f = std::tmpfile();
    {
        Progress p("stage", "items", mode, f);
        for (int i = 1; i <= total; ++i) p.Update(i, total);
        p.Line("a note");
    }
    std::rewind(f);
    std::string out;
    for (int c = std::fgetc(f); c != EOF; c = std::fgetc(f)) out += static_cast<char>(c);
    std::fclose(f);
    return out;
}

int Count(const std::string& s, const std::string& what) {
    int n = 0;
    for (size_t at = s.find(what); at != std::string::npos; at = s.find(what, at + what.size()))
        ++n;
    return n;
}

TEST(Progress, LogModePrintsEachTenthOnItsOwnLine) {
    const std::string out = Drive(ProgressMode::kLog, 100);
    EXPECT_EQ(Count(out, "\n"), 12) << out;  // 1, 10, 20, ..., 100, and the note
    EXPECT_EQ(Count(out, "\r"), 0);
    EXPECT_NE(out.find("stage: items 1/100 (1%)"), std::string::npos) << out;
    EXPECT_NE(out.find("stage: items 50/100 (50%)"), std::string::npos) << out;
    EXPECT_NE(out.find("stage: items 100/100 (100%)"), std::string::npos) << out;
    EXPECT_NE(out.find("stage: a note\n"), std::string::npos);
    EXPECT_EQ(Count(Drive(ProgressMode::kLog, 3), "\n"), 4);  // every step is a new tenth
}

TEST(Progress, TerminalModeRewritesOneLine) {
    const std::string out = Drive(ProgressMode::kTerminal, 100);
    EXPECT_GE(Count(out, "\r"), 2);  // the first step and the last (the rest come too fast)
    EXPECT_EQ(Count(out, "\n"), 2);  // the finished line and the note
    EXPECT_NE(out.find("\rstage: items 100/100 (100%)"), std::string::npos) << out;
    EXPECT_EQ(out.substr(out.size() - std::string("stage: a note\n").size()), "stage: a note\n");
}

TEST(Progress, QuietPrintsNothing) { EXPECT_EQ(Drive(ProgressMode::kQuiet, 50), ""); }

TEST(Progress, FormatStatesRateAndTimeLeft) {
    EXPECT_EQ(Progress::Format("frames", 120, 300, 10.0),
              "frames 120/300 (40%), 12.0 frames/s, 15 s left");
    EXPECT_EQ(Progress::Format("frames", 300, 300, 125.0),
              "frames 300/300 (100%), 2.4 frames/s, 2:05 min in all");
    EXPECT_EQ(Progress::Format("jobs", 3, 0, 0.0), "jobs 3");
}

}  // namespace
}  // namespace utto::app

#pragma once
// Progress of long work on stderr, in one place: a single updating line on a terminal, plain
// lines at each tenth of the work (and at least every 30 s) when stderr is a file or a pipe,
// nothing with --quiet. Pipelines report through callbacks; only this file writes the lines.

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <string>

namespace utto::app {

/// How progress is shown.
enum class ProgressMode { kQuiet, kTerminal, kLog };

/// kQuiet when `quiet`, kTerminal when stderr is a terminal, kLog otherwise.
ProgressMode DetectProgressMode(bool quiet);

/// One stage of counted work ("reconstruct", frames): Update(done, total) after each step.
class Progress {
  public:
    /// `stage` names the work, `unit` the counted items ("frames"); lines go to `out`.
    Progress(std::string stage, std::string unit, ProgressMode mode, std::FILE* out = stderr);
    ~Progress();
    Progress(const Progress&) = delete;
    Progress& operator=(const Progress&) = delete;

    /// Reports `done` of `total` items (total <= 0: unknown); the last call has done == total.
    void Update(int64_t done, int64_t total);
    /// A line of its own (a finished job, a note) that the updating line does not overwrite.
    void Line(const std::string& text);
    /// Ends the updating line on a terminal (also done by the destructor and at done == total).
    void Finish();

    /// "frames 120/300 (40%), 12.3 frames/s, 15 s left" for the given counts and elapsed seconds.
    static std::string Format(const std::string& unit, int64_t done, int64_t total, double seconds);

  private:
    using Clock = std::chrono::steady_clock;
    void Print(const std::string& text, bool final_line);

    std::string stage_, unit_;
    ProgressMode mode_;
    std::FILE* out_;
    Clock::time_point start_, last_;
    int64_t last_tenth_ = -1;
    bool line_open_ = false;
};

}  // namespace utto::app

#include "progress.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cmath>

namespace utto::app {
namespace {

constexpr double kTerminalInterval = 0.1;  ///< seconds between redraws of the updating line
constexpr double kLogInterval = 30.0;      ///< at most this long between two log lines

std::string Duration(double s) {
    if (!std::isfinite(s) || s < 0) return "?";
    const auto t = static_cast<int64_t>(std::llround(s));
    if (t < 60) return fmt::format("{} s", t);
    if (t < 3600) return fmt::format("{}:{:02d} min", t / 60, t % 60);
    return fmt::format("{}:{:02d} h", t / 3600, (t % 3600) / 60);
}

}  // namespace

ProgressMode DetectProgressMode(bool quiet) {
    if (quiet) return ProgressMode::kQuiet;
    return ::isatty(STDERR_FILENO) != 0 ? ProgressMode::kTerminal : ProgressMode::kLog;
}

Progress::Progress(std::string stage, std::string unit, ProgressMode mode, std::FILE* out)
    : stage_(std::move(stage)),
      unit_(std::move(unit)),
      mode_(mode),
      out_(out),
      start_(Clock::now()),
      last_(start_) {}

Progress::~Progress() { Finish(); }

std::string Progress::Format(const std::string& unit, int64_t done, int64_t total, double seconds) {
    const double rate = seconds > 0 ? static_cast<double>(done) / seconds : 0.0;
    std::string s = total > 0 ? fmt::format("{} {}/{} ({}%)", unit, done, total, done * 100 / total)
                              : fmt::format("{} {}", unit, done);
    if (rate > 0) s += fmt::format(", {:.1f} {}/s", rate, unit);
    if (total > 0 && done < total && rate > 0)
        s += ", " + Duration(static_cast<double>(total - done) / rate) + " left";
    if (total > 0 && done >= total) s += ", " + Duration(seconds) + " in all";
    return s;
}

void Progress::Update(int64_t done, int64_t total) {
    if (mode_ == ProgressMode::kQuiet) return;
    const Clock::time_point now = Clock::now();
    const double since_last = std::chrono::duration<double>(now - last_).count();
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const bool final_step = total > 0 && done >= total;
    if (mode_ == ProgressMode::kTerminal) {
        if (!final_step && line_open_ && since_last < kTerminalInterval) return;
    } else {
        const int64_t tenth = total > 0 ? done * 10 / total : -1;
        if (!final_step && tenth == last_tenth_ && since_last < kLogInterval) return;
        last_tenth_ = tenth;
    }
    last_ = now;
    Print(stage_ + ": " + Format(unit_, done, total, elapsed), final_step);
}

void Progress::Line(const std::string& text) {
    if (mode_ == ProgressMode::kQuiet) return;
    Finish();
    std::fprintf(out_, "%s: %s\n", stage_.c_str(), text.c_str());
    std::fflush(out_);
}

void Progress::Finish() {
    if (!line_open_) return;
    std::fputc('\n', out_);
    std::fflush(out_);
    line_open_ = false;
}

void Progress::Print(const std::string& text, bool final_line) {
    if (mode_ == ProgressMode::kTerminal) {
        std::fprintf(out_, "\r%s\x1b[K", text.c_str());  // carriage return, text, erase to line end
        line_open_ = true;
        if (final_line) Finish();
    } else {
        std::fprintf(out_, "%s\n", text.c_str());
    }
    std::fflush(out_);
}

}  // namespace utto::app

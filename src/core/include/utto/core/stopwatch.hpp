#pragma once
// A monotonic stopwatch for the stage times that run records report.

#include <chrono>

namespace utto::core {

/// Measures wall time from construction or the last Restart(), in seconds.
class Stopwatch {
  public:
    Stopwatch() : start_(std::chrono::steady_clock::now()) {}
    /// Seconds since construction or the last Restart().
    [[nodiscard]] double Seconds() const {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    }
    /// Returns Seconds() and starts counting again from now (one stage after another).
    double Lap() {
        const auto now = std::chrono::steady_clock::now();
        const double s = std::chrono::duration<double>(now - start_).count();
        start_ = now;
        return s;
    }
    /// Starts counting again from now.
    void Restart() { start_ = std::chrono::steady_clock::now(); }

  private:
    std::chrono::steady_clock::time_point start_;
};

}  // namespace utto::core

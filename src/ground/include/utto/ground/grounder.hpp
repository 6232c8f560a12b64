#pragma once
// Semantic goal grounding on one labelled map (docs/method.md §4): the map's samples, floor,
// navigation grid, start and path lengths are built once; Ground(label) then yields one candidate
// goal per kept component of that class, ranked by score (area x mean confidence).

#include <optional>
#include <vector>

#include "utto/ground/components.hpp"
#include "utto/ground/goals.hpp"
#include "utto/ground/grid.hpp"
#include "utto/ground/options.hpp"

namespace utto::ground {

/// Seconds per stage.
struct GroundTimings {
    double samples_s = 0, floor_s = 0, grid_s = 0, paths_s = 0, classes_s = 0;
};

/// The grounding of one class.
struct ClassGrounding {
    int32_t label = 0;
    ClassMaskResult mask;
    std::vector<Candidate> candidates;  ///< ranked: score descending, then component id
};

class Grounder {
  public:
    /// `labels` (and `confidence`, empty = 1) per vertex of `map`; `start` in map coordinates,
    /// or none for the largest free region. Throws ConfigError / Error on bad options or input.
    Grounder(const core::Scene& map, const std::vector<int32_t>& labels,
             const std::vector<float>& confidence, const GroundOptions& options,
             const std::optional<Eigen::Vector2d>& start);

    /// Candidates for the class with label id `label` (none when the map has no such vertex).
    [[nodiscard]] ClassGrounding Ground(int32_t label);

    [[nodiscard]] const GroundOptions& options() const { return options_; }
    [[nodiscard]] const MapSamples& samples() const { return samples_; }
    [[nodiscard]] const FloorEstimate& floor() const { return floor_; }
    [[nodiscard]] const NavigationGrid& grid() const { return grid_; }
    [[nodiscard]] const StartCell& start() const { return start_; }
    [[nodiscard]] const std::vector<double>& path_lengths() const { return paths_; }
    [[nodiscard]] const GroundTimings& timings() const { return timings_; }

  private:
    GroundOptions options_;
    MapSamples samples_;
    FloorEstimate floor_;
    NavigationGrid grid_;
    StartCell start_;
    std::vector<double> paths_;
    GroundTimings timings_;
};

}  // namespace utto::ground

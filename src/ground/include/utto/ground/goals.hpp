#pragma once
// Goal poses on the navigation grid (docs/method.md §4): path lengths from a start over the free
// cells, and for each class component the free cell nearest it within the standoff ring
// (standoff_min..standoff_max metres, centre to centre, from its nearest cell), preferring cells
// reachable from the start; the yaw faces the component's centroid.
//
// Paths move between 8-neighbouring free cells (steps of one cell or sqrt(2) cells; a diagonal
// step needs both cells beside it free), so a path length is the shortest such polyline.

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "utto/ground/components.hpp"

namespace utto::ground {

inline constexpr double kUnreachable = std::numeric_limits<double>::infinity();

/// Where paths start and how that was decided.
struct StartCell {
    Eigen::Vector2d requested = Eigen::Vector2d::Zero();  ///< the start asked for (x, y)
    bool given = false;    ///< false: the largest free region's most central cell
    int64_t cell = -1;     ///< -1: no free cell to start from
    double snapped_m = 0;  ///< distance from `requested` to the cell's centre
    std::string reason;    ///< why cell is -1, or how it was chosen
};

/// The start cell: the free cell nearest `requested` within start_snap, or (without a request)
/// the free cell nearest the centroid of the largest 8-connected free region.
StartCell ChooseStart(const NavigationGrid& grid, const std::optional<Eigen::Vector2d>& requested,
                      const GroundOptions& options);

/// Path lengths (m) from `start` over the free cells (kUnreachable elsewhere); Dijkstra.
std::vector<double> PathLengths(const NavigationGrid& grid, int64_t start);

struct Goal {
    double x = 0, y = 0, z = 0, yaw = 0;  ///< z: the floor; yaw: radians from +X towards +Y
    int64_t cell = -1;
    double standoff_m = 0;  ///< distance to the component's nearest cell
};

struct Candidate {
    int component = 0;         ///< ClassComponent::id
    std::optional<Goal> goal;  ///< empty: no free cell in the standoff ring
    bool reachable = false;
    double path_length = kUnreachable;
    std::string reason;  ///< why it is not reachable (empty when it is)
};

/// The candidate of one component given the path lengths from the start.
Candidate PlaceGoal(const ClassComponent& component, const NavigationGrid& grid,
                    const std::vector<double>& path_lengths, const GroundOptions& options);

}  // namespace utto::ground

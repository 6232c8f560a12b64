#pragma once
// The top-down navigation grid of a labelled map (docs/method.md §4). The map is in a gravity frame
// (Z up, as `utto reconstruct` writes mesh.ply and as ground-truth meshes are). Its surface is
// turned into samples (the vertices, plus points on every triangle spaced at most half a cell
// apart, each with the label and confidence of its nearest corner), the floor height is the
// lowest large horizontal level, and every cell of the grid is
//   floor:       a sample lies within floor_tolerance of the floor height;
//   occupied:    a sample lies between floor + floor_clearance and floor + robot_height;
//   traversable: floor and not occupied;
//   free:        traversable with no non-traversable cell within robot_radius of its centre
//                (the erosion of the traversable cells by a disc; cells off the grid count as
//                non-traversable);
//   unknown:     no sample at all.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "utto/core/types.hpp"
#include "utto/ground/options.hpp"

namespace utto::ground {

/// Cell (i, j) covers x in [x0 + i cell, x0 + (i + 1) cell), y in [y0 + j cell, ...): column i,
/// row j counted from the bottom (smallest y). Index = j * width + i.
struct GridFrame {
    double x0 = 0, y0 = 0, cell = 0.05;
    int width = 0, height = 0;

    [[nodiscard]] int64_t Size() const { return static_cast<int64_t>(width) * height; }
    [[nodiscard]] int64_t Index(int i, int j) const { return static_cast<int64_t>(j) * width + i; }
    [[nodiscard]] bool Contains(int i, int j) const {
        return i >= 0 && j >= 0 && i < width && j < height;
    }
    /// The cell holding (x, y) (may lie off the grid).
    [[nodiscard]] Eigen::Vector2i CellOf(double x, double y) const;
    /// The centre of cell (i, j).
    [[nodiscard]] Eigen::Vector2d Center(int i, int j) const;
    [[nodiscard]] Eigen::Vector2d Center(int64_t index) const;
};

/// The map as points: vertices and triangle samples, one contiguous array per attribute.
struct MapSamples {
    std::vector<float> x, y, z;
    std::vector<int32_t> label;     ///< the map's label id
    std::vector<float> confidence;  ///< 1 when the map has none
    [[nodiscard]] size_t Size() const { return x.size(); }
};

/// Samples of `map` (positions, optional faces) with `labels` and optional `confidence` (empty:
/// 1), triangles sampled at most `spacing` apart. Throws Error when the lengths differ.
MapSamples SampleMap(const core::Scene& map, const std::vector<int32_t>& labels,
                     const std::vector<float>& confidence, double spacing);

/// The floor: the lowest horizontal level holding `floor_share` of the largest level (levels are
/// height-histogram bins of `floor_bin` with their two neighbours; a mesh's horizontal faces are
/// weighted by area, a point cloud's points by one).
struct FloorEstimate {
    double z = 0;
    bool found = false;         ///< false: the map has no horizontal level (z = lowest sample)
    double level_weight = 0;    ///< area (m²) or points at the floor level
    double largest_weight = 0;  ///< the largest level's
};
FloorEstimate EstimateFloor(const core::Scene& map, const GroundOptions& options);

struct NavigationGrid {
    GridFrame frame;
    double floor_z = 0;
    std::vector<uint8_t> floor, occupied, traversable, free;  ///< 0/1 per cell
    std::vector<uint8_t> observed;                            ///< some sample in the cell
    std::vector<int32_t> sample_cell;  ///< per sample, its cell index (the grid covers all)

    /// Number of free cells.
    [[nodiscard]] int64_t CountFree() const;
};

/// Builds the grid over the samples' extent padded by robot_radius + 2 cells.
NavigationGrid BuildNavigationGrid(const MapSamples& samples, double floor_z,
                                   const GroundOptions& options);

}  // namespace utto::ground

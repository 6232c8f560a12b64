#pragma once
// The class mask of one class on the navigation grid and its connected components (docs/method.md
// §4): cells under samples of the class (confidence >= min_confidence; a sample marks the cells
// that a cell-sized square centred on it overlaps, so a picture 3 cm thick on a wall covers two or
// three cells, not one, and small wall-mounted objects reach min_component_area), cleaned by an
// opening (the union of openings by a horizontal and a vertical segment of 2 open_cells + 1 cells,
// so that strips one cell wide along X or Y -- doors, windows and pictures in the walls of a
// gravity frame -- survive while specks go) and a closing (a square of 2 close_cells + 1 cells),
// then 8-connected components; those under min_component_area are dropped.

#include <array>
#include <cstdint>
#include <vector>

#include "utto/ground/grid.hpp"

namespace utto::ground {

struct ClassComponent {
    int id = 0;                  ///< 1-based, in the order of the cleaned mask's labelling
    std::vector<int32_t> cells;  ///< cell indices, ascending
    double area_m2 = 0;          ///< cells x cell²
    double mean_confidence = 0;  ///< over the class samples in its cells (1 without any)
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  ///< x, y of the cells; z of the samples
    Eigen::Vector3d box_min = Eigen::Vector3d::Zero(), box_max = Eigen::Vector3d::Zero();
    int64_t samples = 0;  ///< class samples in its cells
    [[nodiscard]] double Score() const { return area_m2 * mean_confidence; }
};

struct ClassMaskResult {
    std::vector<uint8_t> raw, cleaned;  ///< per cell, 0/1
    std::vector<ClassComponent> kept;   ///< components of at least min_component_area
    int dropped_small = 0;              ///< components under min_component_area
    int64_t class_samples = 0;          ///< samples of the class (all confidences)
    int64_t confident_samples = 0;      ///< ... with confidence >= min_confidence
};

/// The components of label `label` (see the header comment).
ClassMaskResult ExtractClassComponents(const MapSamples& samples, const NavigationGrid& grid,
                                       int32_t label, const GroundOptions& options);

}  // namespace utto::ground

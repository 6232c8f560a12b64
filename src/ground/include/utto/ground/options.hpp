#pragma once
// The parameters of semantic goal grounding (docs/method.md §4), one struct with documented
// defaults.

#include <string>

namespace utto::ground {

struct GroundOptions {
    double cell = 0.05;                ///< top-down grid cell (m), > 0
    double robot_radius = 0.25;        ///< free space is eroded by this (m), >= 0
    double robot_height = 1.5;         ///< geometry up to this above the floor blocks (m)
    double floor_clearance = 0.1;      ///< geometry below floor + this does not block (m), >= 0
    double floor_tolerance = 0.05;     ///< a cell is floor when geometry lies this close to it (m)
    double floor_bin = 0.02;           ///< height histogram bin of the floor search (m), > 0
    double floor_share = 0.2;          ///< the floor holds this share of the largest level, (0, 1]
    double standoff_min = 0.3;         ///< goal distance from the component's cells (m), >= 0
    double standoff_max = 1.0;         ///< ... at most (m), > standoff_min
    double min_confidence = 0.0;       ///< class vertices below this confidence are left out
    double min_component_area = 0.04;  ///< smaller components are dropped (m²), >= 0
    int open_cells = 1;                ///< opening by 1 x (2k+1) and (2k+1) x 1 segments; 0 = none
    int close_cells = 1;               ///< closing by a (2k+1)² square; 0 = none
    double start_snap = 0.5;  ///< a start this close to free space starts at its nearest cell (m)

    /// Throws ConfigError naming the field and the bound ("ground.cell = 0: must be > 0").
    void Validate() const;
    /// "MIN:MAX" metres into standoff_min / standoff_max; throws ConfigError on anything else.
    void ParseStandoff(const std::string& text);
};

}  // namespace utto::ground

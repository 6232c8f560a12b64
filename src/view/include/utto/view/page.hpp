#pragma once
// `utto view`: one self-contained HTML page of run folders (three.js and the scene inlined, no
// network), with switchable colourings, a legend, goals, a trajectory and per-point details.

#include <cstdint>
#include <string>
#include <vector>

#include "utto/view/view_scene.hpp"

namespace utto::view {

struct ViewConfig {
    std::vector<std::string> runs;  ///< run folders (segment, reconstruct, ground)
    std::string out = "view.html";  ///< the page
    std::string ground_truth;       ///< optional labelled PLY (per-vertex `label`)
    int64_t max_vertices = 250000;  ///< larger scenes are decimated by vertex clustering
    /// Throws ConfigError naming the field.
    void Validate() const;
};

struct ViewSummary {
    int64_t source_vertices = 0, page_vertices = 0, page_faces = 0;
    double cell = 0.0;                    ///< decimation cell in metres (0 = not decimated)
    std::vector<std::string> colourings;  ///< the colourings the page offers
    std::vector<std::string> present;     ///< names of the predicted classes present
    int goals = 0;                        ///< candidate goals drawn
    int trajectory_poses = 0;
    size_t bytes = 0;  ///< size of the page
    /// "12345 of 50000 vertices, colourings label/confidence/uncertainty, 3 goals, 7.1 MB".
    [[nodiscard]] std::string BriefReport() const;
};

/// True when the build embedded three.js (web/node_modules was installed at configure time).
bool PageLibraryAvailable();

/// The colourings that `scene` supports, in menu order (label, confidence, uncertainty,
/// ground_truth, correct, backbone, height).
std::vector<std::string> Colourings(const ViewScene& scene);

/// The page of `scene` as HTML text; `source_vertices` is stated on it when it differs.
std::string RenderPage(const ViewScene& scene, int64_t source_vertices);

/// Loads the runs, decimates, writes the page atomically. Throws ConfigError when three.js was not
/// embedded, and the loaders' errors.
ViewSummary WriteViewPage(const ViewConfig& config);

/// Writes view.html into every finished job folder of a `utto run` results folder that has a
/// segmentation (labels.ply) and no page yet, with `max_vertices` per page; returns how many.
int WriteRunPages(const std::string& results_dir, int64_t max_vertices);

}  // namespace utto::view

#pragma once
// What a page shows, gathered from run folders: geometry, per-vertex labels, confidence,
// uncertainty, ground truth, backbone-only labels, top-3 probabilities, goals and a trajectory.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "utto/core/types.hpp"
#include "utto/view/goals.hpp"

namespace utto::view {

/// A class of the label set: its name, id and palette colour.
struct PageClass {
    std::string name;
    int id = 0;
    std::array<uint8_t, 3> color{};
};

/// Per-vertex arrays are either empty or one entry per vertex (top-3 arrays three per vertex);
/// class fields hold an index into `classes`, -1 for "not in the label set".
struct ViewScene {
    std::string title;
    std::vector<std::string> sources;  ///< the files read, for the page's footer
    core::Points3f positions;
    core::Faces3i faces;  ///< empty for a point cloud
    std::vector<PageClass> classes;
    std::string label_set;
    std::vector<int16_t> label, ground_truth, backbone;
    std::vector<float> confidence, uncertainty;
    std::vector<int16_t> top_class;  ///< 3 per vertex, best first
    std::vector<float> top_prob;     ///< 3 per vertex
    std::vector<GroundingQuery> goals;
    std::vector<Eigen::Vector3f> trajectory;
    std::vector<std::string> notes;  ///< what was found or missing, shown on the page

    [[nodiscard]] int64_t NumVertices() const { return positions.rows(); }
};

/// Options of LoadViewScene.
struct LoadOptions {
    std::string ground_truth;  ///< a labelled PLY (per-vertex `label`); empty: found beside the run
};

/// Reads run folders of `utto segment`/`refine` (labels.ply, run.json, probs.npy, unary.npy,
/// metrics.json), `utto reconstruct` (mesh.ply, trajectory.txt) and `utto ground` (goals.json)
/// into one scene. Geometry comes from the segmentation, else the reconstruction, else the map the
/// goals were grounded on. Throws ConfigError / FileError naming the folder or file and field.
ViewScene LoadViewScene(const std::vector<std::string>& run_dirs, const LoadOptions& options = {});

/// The scene restricted to the vertices `kept` (ascending original indices) and `faces` over
/// them; top-3 arrays and everything not per-vertex are carried over.
ViewScene SubsetVertices(const ViewScene& scene, const std::vector<int32_t>& kept,
                         const core::Faces3i& faces);

/// Indices of the classes that occur in `field` (ascending, -1 excluded).
std::vector<int> ClassesPresent(const std::vector<int16_t>& field, int num_classes);

}  // namespace utto::view

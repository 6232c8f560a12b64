#pragma once
// `utto tta-plan`: the test-time augmentations of a geometry-only scene, for an external backbone.

#include <string>

#include "utto/core/augmentation.hpp"

namespace utto::pipelines {

struct TtaPlanConfig {
    std::string scene;          ///< input PLY (mesh or point cloud)
    std::string out_dir;        ///< receives plan.json and view_0.ply .. view_{M-1}.ply
    core::TtaPlanOptions plan;  ///< views, seed, scale range, flips
    std::string command_line;   ///< recorded in plan.json
};

struct TtaPlanReport {
    int views = 0;
    int64_t vertices = 0;
    std::string plan_path;
};

/// Writes DIR/plan.json (each augmentation's yaw, scale, flip and 4x4 matrix) and the augmented
/// scenes DIR/view_{m}.ply (identity first, positions, normals and faces only).
TtaPlanReport RunTtaPlan(const TtaPlanConfig& config);

}  // namespace utto::pipelines

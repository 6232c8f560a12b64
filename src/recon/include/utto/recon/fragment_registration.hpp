#pragma once
// Geometry-only fragment registration and global pose optimisation (docs/method.md §1.2-§1.5):
// odometry edges between consecutive fragments by multi-scale point-to-plane ICP; loop-closure
// candidates between fragments that overlap in space under the tracked poses, registered by the
// same ICP from the tracked relative pose and verified (inlier fraction, a bounded correction);
// a pose graph with line processes (Choi et al. 2015, Open3D GlobalOptimization) that prunes false
// loops; then a multi-scale ICP refinement pass.

#include <Eigen/Geometry>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "utto/core/types.hpp"

namespace utto::recon {

struct FragmentConfig {
    int frames_per_fragment = 100;     ///< frames per fragment (submap)
    double fragment_voxel = 0.02;      ///< TSDF voxel of the fragment maps (m)
    double registration_voxel = 0.05;  ///< point cloud downsampling for FPFH / RANSAC (m)
    std::vector<double> icp_distances = {0.08, 0.04,
                                         0.02};  ///< multi-scale ICP gates, coarse to fine
    double loop_min_fitness = 0.3;               ///< ICP inlier fraction a loop closure needs
    /// Loop candidates: "spatial" (default) pairs the fragments whose occupied cells overlap under
    /// the tracked poses and registers them by ICP from the tracked relative pose; "all" tries
    /// every non-adjacent pair by FPFH + RANSAC + ICP (quadratic in the fragments).
    std::string loop_search = "spatial";
    double loop_cell = 0.1;         ///< occupancy cell of the spatial search (m)
    double loop_min_overlap = 0.3;  ///< share of the smaller fragment's cells the other occupies
    int loop_max_partners = 4;      ///< earlier fragments a fragment is tested against, at most
    /// A spatial loop closure may move the tracked relative pose by at most this much (drift that
    /// large is beyond what ICP from the tracked pose can be trusted to have found).
    double loop_max_correction_m = 0.2;
    double loop_max_correction_deg = 10.0;
    int ransac_iterations = 100000;
    double ransac_confidence = 0.999;
    double edge_prune_threshold = 0.25;    ///< line-process weight under which a loop is pruned
    double preference_loop_closure = 5.0;  ///< Open3D's default for fragment registration
    int seed = 1;                          ///< RANSAC sampling seed
    /// ICP between consecutive fragments may correct the tracked odometry by at most this much;
    /// a larger move is a slide along a direction the overlap leaves free, and the tracked
    /// odometry is kept instead.
    double odometry_max_correction_m = 0.05;
    double odometry_max_correction_deg = 2.0;

    /// Throws ConfigError naming the field and bound.
    void Validate() const;
    /// The fields for run records.
    [[nodiscard]] nlohmann::json ToJson() const;
};

struct PoseGraphSummary {
    int fragments = 0;
    int odometry_edges = 0;
    int loop_pairs_tested = 0;       ///< non-adjacent pairs registered (candidates)
    int loop_candidates = 0;         ///< of them, accepted into the pose graph
    int loop_rejected_fitness = 0;   ///< rejected: inlier fraction under loop_min_fitness
    int loop_rejected_distance = 0;  ///< rejected: correction beyond loop_max_correction_*
    int loop_edges_kept = 0;         ///< accepted loops left after line-process pruning
    /// Seconds: fragment clouds and features, odometry edges, loop search and registration, the
    /// two optimisations, the refinement's registrations.
    double seconds_prepare = 0, seconds_odometry = 0, seconds_loops = 0, seconds_optimise = 0,
           seconds_refine = 0;
    int odometry_corrections_refused =
        0;  ///< odometry ICP results beyond the correction bound (both passes)
    std::string message;
    /// "3 fragments, 2 odometry edges, 1/1 loop closures kept".
    [[nodiscard]] std::string BriefReport() const;
    /// The counts for run records.
    [[nodiscard]] nlohmann::json ToJson() const;
};

/// Optimises world-from-fragment poses. `clouds` are fragment surfaces (positions + normals) in
/// fragment coordinates; `initial` are the poses from frame-to-model tracking.
std::vector<Eigen::Isometry3d> OptimiseFragmentPoses(const std::vector<core::Scene>& clouds,
                                                     const std::vector<Eigen::Isometry3d>& initial,
                                                     const FragmentConfig& config,
                                                     PoseGraphSummary& summary);

}  // namespace utto::recon

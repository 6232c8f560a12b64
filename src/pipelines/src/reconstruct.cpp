#include "utto/pipelines/reconstruct.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>

#include "utto/core/error.hpp"
#include "utto/io/atomic_file.hpp"
#include "utto/io/ply.hpp"
#include "utto/io/provenance.hpp"
#include "utto/recon/io/depth_sequence.hpp"
#include "utto/recon/io/ground_truth.hpp"
#include "utto/recon/mesh_cleanup.hpp"
#include "utto/recon/se3.hpp"
#include "utto/recon/trajectory_metrics.hpp"

namespace utto::pipelines {
namespace {

using Clock = std::chrono::steady_clock;
double Since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

std::string TumLine(double stamp, const Eigen::Isometry3d& pose) {
    const Eigen::Quaterniond q(pose.rotation());
    const Eigen::Vector3d t = pose.translation();
    char buf[256];
    std::snprintf(buf, sizeof(buf), "%.6f %.9f %.9f %.9f %.9f %.9f %.9f %.9f\n", stamp, t.x(), t.y(), t.z(), q.x(),
                  q.y(), q.z(), q.w());
    return buf;
}


}  // namespace

void ReconstructConfig::Validate() const {
    if (input.empty()) throw ConfigError("reconstruct.input: must be given");
    if (out.empty()) throw ConfigError("reconstruct.out: must be given");
    recon::io::ParseDepthFormat(format);
    if (depth_scale && !(*depth_scale > 0)) throw ConfigError("reconstruct.depth_scale: must be > 0");
    if (!(max_depth > 0)) throw ConfigError("reconstruct.max_depth: must be > 0");
    if (first_frame < 0) throw ConfigError("reconstruct.frames: start must be >= 0");
    if (end_frame >= 0 && end_frame <= first_frame) throw ConfigError("reconstruct.frames: need a < b");
    tracker.Validate();
    mesh.Validate();
    fragments.Validate();
    if (world_frame != "gravity" && world_frame != "first-camera")
        throw ConfigError("reconstruct.world_frame = '" + world_frame + "': expected gravity or first-camera");
    gravity.Validate();
}

std::string ReconstructSummary::BriefReport() const {
    std::ostringstream s;
    s << frames << " frames (" << frames_dropped << " dropped), " << vertices << " vertices, " << triangles
      << " triangles, " << fps_track_integrate << " fps tracking+integration, " << seconds_total << " s";
    if (has_ate) s << ", ATE RMSE " << ate_rmse * 100.0 << " cm";
    return s.str();
}

ReconstructSummary RunReconstruct(const ReconstructConfig& config, const std::function<void(int64_t, int64_t)>& progress) {
    config.Validate();
    const auto t_start = Clock::now();
    recon::io::SequenceOverrides overrides;
    overrides.intrinsics = config.intrinsics;
    overrides.depth_scale = config.depth_scale;
    overrides.max_depth = config.max_depth;
    const recon::io::DepthSequence seq(config.input, recon::io::ParseDepthFormat(config.format), overrides);
    const auto total = static_cast<int64_t>(seq.NumFrames());
    const int64_t first = std::min(config.first_frame, total);
    const int64_t end = config.end_frame < 0 ? total : std::min(config.end_frame, total);
    if (end <= first) throw ConfigError("reconstruct.frames: selects no frame of the " + std::to_string(total) + " frames");
    io::StagedOutputDir out(config.out);

    // Tracking and fusion see depth and intrinsics only.
    recon::DenseTracker tracker(config.tracker, seq.intrinsics());
    const int64_t fpf = config.fragments.frames_per_fragment;
    bool use_fragments = config.use_fragments && end - first > fpf;
    recon::TsdfConfig frag_cfg = config.tracker.tsdf;
    frag_cfg.voxel_size = config.fragments.fragment_voxel;
    frag_cfg.truncation = 0;
    std::unique_ptr<recon::TsdfVolume> fragment;
    std::vector<Scene> fragment_clouds;
    std::vector<Eigen::Isometry3d> fragment_origins;
    const auto close_fragment = [&] {
        if (!fragment) return;
        recon::MeshSummary ms;
        recon::MeshCleanupConfig mc;
        mc.min_component_triangles = 50;
        fragment_clouds.push_back(recon::ExtractMesh(*fragment, mc, ms));
        fragment.reset();
    };
    std::vector<Eigen::Isometry3d> poses;
    std::vector<int64_t> dropped;
    std::vector<bool> integrated;
    nlohmann::json tracking = nlohmann::json::array();
    double t_read = 0, t_track = 0, t_integrate = 0, t_raycast = 0, t_fragments = 0;
    for (int64_t i = first; i < end; ++i) {
        auto t0 = Clock::now();
        const recon::DepthImage depth = seq.LoadDepth(static_cast<size_t>(i));
        t_read += Since(t0);
        const recon::FrameResult r = tracker.Process(depth);
        t_track += r.seconds_track;
        t_integrate += r.seconds_integrate;
        t_raycast += r.seconds_raycast;
        poses.push_back(r.pose);
        integrated.push_back(r.integrated);
        tracking.push_back({r.tracked ? 1 : 0, r.icp.inliers, r.icp.valid_pixels, std::round(r.icp.rmse * 1e5) / 100.0,
                            r.icp.degenerate_directions, std::round(r.icp.min_eigen_ratio * 1e4) / 1e4, r.icp.message});
        if (!r.integrated) dropped.push_back(i);
        if (use_fragments) {
            t0 = Clock::now();
            if ((i - first) % fpf == 0) {
                close_fragment();
                fragment = std::make_unique<recon::TsdfVolume>(frag_cfg);
                fragment_origins.push_back(r.pose);
            }
            if (r.integrated) fragment->Integrate(depth, seq.intrinsics(), fragment_origins.back().inverse() * r.pose);
            t_fragments += Since(t0);
        }
        if (progress) progress(i - first + 1, end - first);
    }
    double t_registration = 0, t_reintegrate = 0;
    recon::PoseGraphSummary graph_summary;
    std::unique_ptr<recon::TsdfVolume> final_volume;
    // A track lost for over a fifth of the frames cannot be repaired by registering fragments
    // (and Open3D 0.16's FPFH crashes on such fragments): keep the tracked trajectory.
    const bool track_lost = static_cast<double>(dropped.size()) > 0.2 * static_cast<double>(end - first);
    if (use_fragments && track_lost) {
        fragment.reset();
        use_fragments = false;
    }
    if (use_fragments) {
        auto t0 = Clock::now();
        close_fragment();
        t_fragments += Since(t0);
        t0 = Clock::now();
        const auto optimised = recon::OptimiseFragmentPoses(fragment_clouds, fragment_origins, config.fragments, graph_summary);
        for (size_t k = 0; k < poses.size(); ++k) {
            const size_t f = k / static_cast<size_t>(fpf);
            poses[k] = recon::Orthonormalised(optimised[f] * fragment_origins[f].inverse() * poses[k]);
        }
        t_registration = Since(t0);
        // Re-integrate the whole sequence with the optimised trajectory into one TSDF.
        t0 = Clock::now();
        final_volume = std::make_unique<recon::TsdfVolume>(config.tracker.tsdf);
        for (int64_t i = first; i < end; ++i)
            if (integrated[static_cast<size_t>(i - first)])
                final_volume->Integrate(seq.LoadDepth(static_cast<size_t>(i)), seq.intrinsics(), poses[static_cast<size_t>(i - first)]);
        t_reintegrate = Since(t0);
    }
    auto t0 = Clock::now();
    recon::MeshSummary mesh_summary;
    Scene mesh = recon::ExtractMesh(final_volume ? *final_volume : tracker.volume(), config.mesh, mesh_summary);
    const double t_mesh = Since(t0);
    // The outputs' world: gravity-aligned from the mesh and the integrated frames' poses.
    t0 = Clock::now();
    nlohmann::json world = {{"mode", config.world_frame}};
    if (config.world_frame == "gravity") {
        std::vector<Eigen::Isometry3d> used;
        for (size_t k = 0; k < poses.size(); ++k)
            if (integrated[k]) used.push_back(poses[k]);
        const recon::GravityFrame g = recon::EstimateGravityFrame(mesh, used, config.gravity);
        recon::TransformRigid(mesh, g.world_from_input);
        for (auto& p : poses) p = recon::Orthonormalised(g.world_from_input * p);
        world["world_from_tracking"] = io::MatrixToJson(g.world_from_input.matrix());
        world["up"] = g.up_from_surfaces ? "horizontal surfaces" : "the cameras' mean up (too little horizontal surface)";
        world["up_correction_deg"] = g.up_correction_deg;
        world["horizontal_area_m2"] = g.horizontal_area_m2;
        world["total_area_m2"] = g.total_area_m2;
        world["up_from_surfaces"] = g.up_from_surfaces;
        world["floor_found"] = g.floor_found;
        world["yaw_from_walls"] = g.yaw_from_walls;
        world["z0"] = g.floor_found ? "the lowest horizontal level below the cameras (the floor where the scan sees it)"
                                    : "the first camera (no horizontal level below the cameras)";
        world["floor_area_m2"] = g.floor_area_m2;
        world["first_camera_height_m"] = g.first_camera_height_m;
        world["yaw"] = g.yaw_from_walls ? "walls along X and Y" : "X along the first camera's right (walls too few or not at right angles)";
        world["wall_area_m2"] = g.wall_area_m2;
        world["wall_agreement"] = g.wall_agreement;
        world["xy0"] = "the first camera";
    } else {
        world["world_from_tracking"] = io::MatrixToJson(Eigen::Matrix4d::Identity());
    }
    const double t_world = Since(t0);

    ReconstructSummary summary;
    summary.frames = end - first;
    summary.frames_dropped = static_cast<int64_t>(dropped.size());
    summary.vertices = mesh_summary.vertices;
    summary.triangles = mesh_summary.triangles;
    summary.fragments = use_fragments ? graph_summary.fragments : 1;
    summary.loop_closures = graph_summary.loop_edges_kept;
    const double t_loop = t_track + t_integrate + t_raycast;
    summary.fps_track_integrate = t_loop > 0 ? static_cast<double>(summary.frames) / t_loop : 0.0;

    nlohmann::json doc = io::RunRecordHeader(config.command_line, false);
    nlohmann::json inputs = nlohmann::json::array();
    for (const auto& f : seq.index_files()) inputs.push_back(io::DescribeInput(f));
    nlohmann::json streams = {"depth", "depth intrinsics"};
    // Evaluation only, after the reconstruction is complete: ground-truth poses.
    if (config.evaluate_ground_truth) {
        const auto gt = recon::io::ReadGroundTruth(seq);
        for (const auto& f : recon::io::GroundTruthFiles(seq))
            if (f != config.input) inputs.push_back(io::DescribeInput(f));
        streams.push_back("ground-truth poses (evaluation only, read after reconstruction)");
        std::vector<Eigen::Isometry3d> ref(poses.size(), Eigen::Isometry3d::Identity());
        std::vector<bool> valid(poses.size(), false);
        for (int64_t i = first; i < end; ++i) {
            const auto& g = gt[static_cast<size_t>(i)];
            if (!g) continue;
            ref[static_cast<size_t>(i - first)].matrix() = *g;
            valid[static_cast<size_t>(i - first)] = true;
        }
        const recon::TrajectoryErrors e = recon::EvaluateTrajectory(poses, ref, valid);
        doc["ground_truth"] = {{"frames_with_pose", e.pairs},
                               {"ate_rmse_m", e.ate_rmse},
                               {"ate_mean_m", e.ate_mean},
                               {"ate_max_m", e.ate_max},
                               {"rpe_trans_rmse_m", e.rpe_trans_rmse},
                               {"rpe_rot_rmse_deg", e.rpe_rot_rmse_deg},
                               {"alignment", "SE(3), Umeyama without scale"},
                               {"alignment_matrix", io::MatrixToJson(e.alignment.matrix())},
                               {"position_spread_m", e.position_spread}};
        // A short or straight walk leaves the positions' alignment free to turn about the walk's
        // line: the mesh then follows the whole poses (centres and orientations).
        doc["ground_truth"]["mesh_alignment"] =
            e.mesh_alignment_by_poses ? "SE(3) of the whole poses (camera centres and axes at 1 m): the positions span under " +
                           std::to_string(static_cast<int>(std::lround(100 * recon::kMinAlignmentSpread))) +
                           " cm across their second axis"
                     : "alignment_matrix";
        doc["ground_truth"]["mesh_alignment_matrix"] = io::MatrixToJson(e.mesh_alignment.matrix());
        doc["ground_truth"]["mesh_gt_frame"] = "mesh.ply mapped by mesh_alignment_matrix (evaluation only)";
        Scene aligned = mesh;
        recon::TransformRigid(aligned, e.mesh_alignment);
        io::WritePly(out.Path("mesh_gt_frame.ply"), aligned);
        summary.has_ate = e.pairs >= 3;
        summary.ate_rmse = e.ate_rmse;
    }
    std::string traj;
    for (int64_t i = first; i < end; ++i) traj += TumLine(seq.Timestamp(static_cast<size_t>(i)), poses[static_cast<size_t>(i - first)]);
    io::WriteTextAtomic(out.Path("trajectory.txt"), traj);
    io::WritePly(out.Path("mesh.ply"), mesh);
    summary.seconds_total = Since(t_start);

    const auto& k = seq.intrinsics();
    const auto& tc = config.tracker;
    doc["input"] = {{"path", config.input}, {"format", recon::io::DepthFormatName(seq.format())}, {"files", inputs}};
    doc["streams_read"] = streams;
    doc["streams_not_read"] = {"colour"};
    doc["intrinsics"] = {{"fx", k.fx}, {"fy", k.fy}, {"cx", k.cx}, {"cy", k.cy}, {"width", k.width},
                         {"height", k.height}, {"source", seq.intrinsics_source()}};
    doc["depth_scale"] = seq.depth_scale();
    doc["parameters"] = {{"voxel_size", tc.tsdf.voxel_size},
                         {"truncation", tc.tsdf.Truncation()},
                         {"max_weight", tc.tsdf.max_weight},
                         {"max_depth", config.max_depth},
                         {"max_tracking_width", tc.max_tracking_width},
                         {"tracking_level", tracker.tracking_level()},
                         {"icp_iterations", tc.icp.iterations},
                         {"icp_max_distance", tc.icp.max_distance},
                         {"icp_min_distance", tc.icp.min_distance},
                         {"icp_max_normal_angle_deg", tc.icp.max_normal_angle_deg},
                         {"icp_huber_delta", tc.icp.huber_delta},
                         {"icp_degeneracy_ratio", tc.icp.degeneracy_ratio},
                         {"tracker_hold_release_rmse", tc.hold_release_rmse},
                         {"tracker_restart_jump_m", tc.restart_jump},
                         {"icp_motion_prior", tc.icp.motion_prior},
                         {"icp_residual_normals", tc.icp.smooth_normal_residuals ? "smooth" : "vertex"},
                         {"icp_depth_weight_reference_m", tc.icp.depth_weight_reference},
                         {"tracking_filter_radius", tc.bilateral_radius},
                         {"constant_velocity", tc.constant_velocity},
                         {"min_component_triangles", config.mesh.min_component_triangles},
                         {"merge_distance_voxels", config.mesh.merge_distance_voxels},
                         {"taubin_iterations", config.mesh.taubin_iterations}};
    doc["frames"] = {{"sequence_total", total}, {"first", first}, {"end", end}, {"used", summary.frames - summary.frames_dropped},
                     {"dropped", dropped}};
    doc["seconds"] = {{"read_depth", t_read},         {"track", t_track},
                      {"integrate", t_integrate},     {"raycast", t_raycast},
                      {"fragments", t_fragments},     {"registration_pose_graph", t_registration},
                      {"reintegrate", t_reintegrate}, {"mesh", t_mesh},
                      {"world_frame", t_world},
                      {"total", summary.seconds_total}};
    doc["pose_graph"] = {{"used", use_fragments},
                         {"skipped_track_lost", track_lost && config.use_fragments},
                         {"frames_per_fragment", fpf},
                         {"fragments", summary.fragments},
                         {"odometry_edges", graph_summary.odometry_edges},
                         {"odometry_corrections_refused", graph_summary.odometry_corrections_refused},
                         {"loop_candidates", graph_summary.loop_candidates},
                         {"loop_edges_kept", graph_summary.loop_edges_kept},
                         {"fragment_voxel", config.fragments.fragment_voxel},
                         {"registration_voxel", config.fragments.registration_voxel},
                         {"icp_distances", config.fragments.icp_distances}};
    doc["tracking"] = {{"columns", {"tracked", "inliers", "valid_pixels", "rmse_mm", "degenerate_directions_held",
                                    "min_eigen_ratio", "message"}},
                       {"frames", tracking}};
    doc["world_frame"] = world;
    doc["fps_track_integrate"] = summary.fps_track_integrate;
    doc["mesh"] = {{"vertices", mesh_summary.vertices}, {"triangles", mesh_summary.triangles},
                   {"components_dropped", mesh_summary.components_dropped},
                   {"triangles_dropped", mesh_summary.triangles_dropped}, {"colour", false}};
    doc["method"] = use_fragments ? "frame-to-model ICP; fragments, FPFH+RANSAC+ICP registration, line-process pose graph, "
                                    "multi-scale ICP refinement, re-integration"
                                  : "frame-to-model point-to-plane ICP against the ray-cast TSDF (one fragment)";
    io::WriteJson(out.Path("run.json"), doc);
    out.Commit();
    return summary;
}

}  // namespace utto::pipelines

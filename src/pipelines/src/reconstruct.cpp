#include "utto/pipelines/reconstruct.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

#include "utto/core/error.hpp"
#include "utto/core/stopwatch.hpp"
#include "utto/io/atomic_file.hpp"
#include "utto/io/ply.hpp"
#include "utto/io/provenance.hpp"
#include "utto/recon/io/depth_sequence.hpp"
#include "utto/recon/io/ground_truth.hpp"
#include "utto/recon/mesh_cleanup.hpp"
#include "utto/recon/trajectory_metrics.hpp"

namespace utto::pipelines {
namespace {

/// Frames [first, end) of a depth sequence.
class SequenceFrames final : public recon::DepthFrames {
  public:
    SequenceFrames(const recon::io::DepthSequence& seq, int64_t first, int64_t end)
        : seq_(seq), first_(first), end_(end) {}
    [[nodiscard]] int64_t size() const override { return end_ - first_; }
    [[nodiscard]] recon::DepthImage Load(int64_t index) const override {
        return seq_.LoadDepth(static_cast<size_t>(first_ + index));
    }

  private:
    const recon::io::DepthSequence& seq_;
    int64_t first_, end_;
};

recon::io::DepthSequence OpenSequence(const ReconstructConfig& config) {
    recon::io::SequenceOverrides overrides;
    overrides.intrinsics = config.intrinsics;
    overrides.depth_scale = config.depth_scale;
    overrides.max_depth = config.max_depth;
    return {config.input, recon::io::ParseDepthFormat(config.format), overrides};
}

std::string TumTrajectory(const recon::io::DepthSequence& seq, int64_t first,
                          const std::vector<Eigen::Isometry3d>& poses) {
    std::string text;
    for (size_t k = 0; k < poses.size(); ++k) {
        const Eigen::Quaterniond q(poses[k].rotation());
        const Eigen::Vector3d t = poses[k].translation();
        char buf[256];
        std::snprintf(buf, sizeof(buf), "%.6f %.9f %.9f %.9f %.9f %.9f %.9f %.9f\n",
                      seq.Timestamp(static_cast<size_t>(first) + k), t.x(), t.y(), t.z(), q.x(),
                      q.y(), q.z(), q.w());
        text += buf;
    }
    return text;
}

/// The record without the ground truth and the total time.
nlohmann::json RunRecord(const ReconstructConfig& config, const recon::io::DepthSequence& seq,
                         int64_t first, int64_t end, const recon::Reconstructor::Summary& r) {
    nlohmann::json doc = io::RunRecordHeader(config.command_line, false);
    doc.update(r.ToJson());
    doc["world_frame"]["world_from_tracking"] = io::MatrixToJson(r.world_from_tracking.matrix());
    nlohmann::json files = nlohmann::json::array();
    for (const auto& f : seq.index_files()) files.push_back(io::DescribeInput(f));
    const auto& k = seq.intrinsics();
    doc["input"] = {{"path", config.input},
                    {"format", recon::io::DepthFormatName(seq.format())},
                    {"files", files}};
    doc["streams_read"] = {"depth", "depth intrinsics"};
    doc["streams_not_read"] = {"colour"};
    doc["intrinsics"] = {{"fx", k.fx},
                         {"fy", k.fy},
                         {"cx", k.cx},
                         {"cy", k.cy},
                         {"width", k.width},
                         {"height", k.height},
                         {"source", seq.intrinsics_source()}};
    doc["depth_scale"] = seq.depth_scale();
    doc["parameters"] = config.ToJson();
    doc["parameters"]["tracking_level"] = r.tracking_level;
    std::vector<int64_t> dropped;
    for (const int64_t d : r.dropped) dropped.push_back(first + d);
    doc["frames"] = {{"sequence_total", seq.NumFrames()},
                     {"first", first},
                     {"end", end},
                     {"used", r.frames - static_cast<int64_t>(r.dropped.size())},
                     {"dropped", dropped}};
    return doc;
}

/// Evaluation only, after the reconstruction is complete: ATE/RPE against the ground-truth poses
/// into doc["ground_truth"], and OUT/mesh_gt_frame.ply (the mesh in the ground truth's frame).
recon::TrajectoryErrors EvaluateGroundTruth(const ReconstructConfig& config,
                                            const recon::io::DepthSequence& seq, int64_t first,
                                            const recon::Reconstructor& reconstructor,
                                            io::StagedOutputDir& out, nlohmann::json& doc) {
    const auto gt = recon::io::ReadGroundTruth(seq);
    for (const auto& f : recon::io::GroundTruthFiles(seq))
        if (f != config.input) doc["input"]["files"].push_back(io::DescribeInput(f));
    doc["streams_read"].push_back(
        "ground-truth poses (evaluation only, read after reconstruction)");
    const auto& poses = reconstructor.poses();
    std::vector<Eigen::Isometry3d> ref(poses.size(), Eigen::Isometry3d::Identity());
    std::vector<bool> valid(poses.size(), false);
    for (size_t k = 0; k < poses.size(); ++k) {
        const auto& g = gt[static_cast<size_t>(first) + k];
        if (!g) continue;
        ref[k].matrix() = *g;
        valid[k] = true;
    }
    const recon::TrajectoryErrors e = recon::EvaluateTrajectory(poses, ref, valid);
    // A short or straight walk leaves the positions' alignment free to turn about the walk's
    // line: the mesh then follows the whole poses (centres and orientations).
    const std::string by_poses =
        "SE(3) of the whole poses (camera centres and axes at 1 m): the positions span under " +
        std::to_string(static_cast<int>(std::lround(100 * recon::kMinAlignmentSpread))) +
        " cm across their second axis";
    doc["ground_truth"] = {
        {"frames_with_pose", e.pairs},
        {"ate_rmse_m", e.ate_rmse},
        {"ate_mean_m", e.ate_mean},
        {"ate_max_m", e.ate_max},
        {"rpe_trans_rmse_m", e.rpe_trans_rmse},
        {"rpe_rot_rmse_deg", e.rpe_rot_rmse_deg},
        {"alignment", "SE(3), Umeyama without scale"},
        {"alignment_matrix", io::MatrixToJson(e.alignment.matrix())},
        {"position_spread_m", e.position_spread},
        {"mesh_alignment", e.mesh_alignment_by_poses ? by_poses : "alignment_matrix"},
        {"mesh_alignment_matrix", io::MatrixToJson(e.mesh_alignment.matrix())},
        {"mesh_gt_frame", "mesh.ply mapped by mesh_alignment_matrix (evaluation only)"}};
    core::Scene aligned = reconstructor.mesh();
    recon::TransformRigid(aligned, e.mesh_alignment);
    io::WritePly(out.Path("mesh_gt_frame.ply"), aligned);
    return e;
}

}  // namespace

void ReconstructConfig::Validate() const {
    if (input.empty()) throw core::ConfigError("reconstruct.input: must be given");
    if (out.empty()) throw core::ConfigError("reconstruct.out: must be given");
    recon::io::ParseDepthFormat(format);
    if (depth_scale && !(*depth_scale > 0))
        throw core::ConfigError("reconstruct.depth_scale: must be > 0");
    if (!(max_depth > 0)) throw core::ConfigError("reconstruct.max_depth: must be > 0");
    if (first_frame < 0) throw core::ConfigError("reconstruct.frames: start must be >= 0");
    if (end_frame >= 0 && end_frame <= first_frame)
        throw core::ConfigError("reconstruct.frames: need a < b");
    reconstruction.Validate();
}

nlohmann::json ReconstructConfig::ToJson() const {
    nlohmann::json j = reconstruction.ToJson();
    j["max_depth"] = max_depth;
    return j;
}

std::string ReconstructSummary::BriefReport() const {
    std::ostringstream s;
    s << frames << " frames (" << frames_dropped << " dropped), " << vertices << " vertices, "
      << triangles << " triangles, " << fps_track_integrate << " fps tracking+integration, "
      << seconds_total << " s";
    if (has_ate) s << ", ATE RMSE " << ate_rmse * 100.0 << " cm";
    return s.str();
}

ReconstructSummary RunReconstruct(const ReconstructConfig& config,
                                  const recon::Reconstructor::Progress& progress) {
    config.Validate();
    const core::Stopwatch clock;
    const recon::io::DepthSequence seq = OpenSequence(config);
    const auto total = static_cast<int64_t>(seq.NumFrames());
    const int64_t first = std::min(config.first_frame, total);
    const int64_t end = config.end_frame < 0 ? total : std::min(config.end_frame, total);
    if (end <= first)
        throw core::ConfigError("reconstruct.frames: selects no frame of the " +
                                std::to_string(total) + " frames");
    io::StagedOutputDir out(config.out);

    // Tracking and fusion see depth and intrinsics only.
    recon::Reconstructor reconstructor(config.reconstruction, seq.intrinsics());
    const recon::Reconstructor::Summary& r =
        reconstructor.Run(SequenceFrames(seq, first, end), progress);
    nlohmann::json doc = RunRecord(config, seq, first, end, r);
    ReconstructSummary summary;
    summary.frames = r.frames;
    summary.frames_dropped = static_cast<int64_t>(r.dropped.size());
    summary.vertices = r.mesh.vertices;
    summary.triangles = r.mesh.triangles;
    summary.fragments = r.Fragments();
    summary.loop_closures = r.pose_graph.loop_edges_kept;
    summary.fps_track_integrate = r.FpsTrackIntegrate();
    if (config.evaluate_ground_truth) {
        const recon::TrajectoryErrors e =
            EvaluateGroundTruth(config, seq, first, reconstructor, out, doc);
        summary.has_ate = e.pairs >= 3;
        summary.ate_rmse = e.ate_rmse;
    }
    io::WriteTextAtomic(out.Path("trajectory.txt"),
                        TumTrajectory(seq, first, reconstructor.poses()));
    io::WritePly(out.Path("mesh.ply"), reconstructor.mesh());
    summary.seconds_total = clock.Seconds();
    doc["seconds"]["total"] = summary.seconds_total;
    io::WriteJson(out.Path("run.json"), doc);
    out.Commit();
    return summary;
}

}  // namespace utto::pipelines

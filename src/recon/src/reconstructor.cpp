#include "utto/recon/reconstructor.hpp"

#include <cmath>
#include <future>
#include <nlohmann/json.hpp>
#include <numeric>
#include <sstream>

#include "utto/core/error.hpp"
#include "utto/core/stopwatch.hpp"
#include "utto/recon/mesh_cleanup.hpp"
#include "utto/recon/se3.hpp"

namespace utto::recon {
namespace {

/// Reads the frames `order` lists, in that order, one ahead: the next frame is read (file I/O and
/// PNG decoding, serial) on a thread of its own while the caller tracks or fuses the current one.
/// On two cores the read competes with the tracker's loops (a 1000-frame scan: ~2 s more
/// tracking, ~3 s less waiting for frames, ~1.5 s less re-integration). One read is in flight at
/// a time, so DepthFrames::Load is never called concurrently; what a read throws comes out of
/// Next().
class ReadAhead {
  public:
    ReadAhead(const DepthFrames& frames, std::vector<int64_t> order)
        : frames_(frames), order_(std::move(order)) {
        Start();
    }
    ReadAhead(const ReadAhead&) = delete;
    ReadAhead& operator=(const ReadAhead&) = delete;
    ~ReadAhead() {
        if (pending_.valid()) pending_.wait();
    }

    /// The next frame of the order (call at most order.size() times).
    DepthImage Next() {
        DepthImage depth = pending_.get();
        ++next_;
        Start();
        return depth;
    }

  private:
    void Start() {
        if (next_ >= order_.size()) return;
        const int64_t index = order_[next_];
        pending_ = std::async(std::launch::async, [this, index] { return frames_.Load(index); });
    }

    const DepthFrames& frames_;
    std::vector<int64_t> order_;
    size_t next_ = 0;
    std::future<DepthImage> pending_;
};

}  // namespace

std::string WorldFrameName(WorldFrame frame) {
    return frame == WorldFrame::kGravity ? "gravity" : "first-camera";
}

WorldFrame ParseWorldFrame(const std::string& name) {
    if (name == "gravity") return WorldFrame::kGravity;
    if (name == "first-camera") return WorldFrame::kFirstCamera;
    throw core::ConfigError("reconstruct.world_frame = '" + name +
                            "': expected gravity or first-camera");
}

void Reconstructor::Options::Validate() const {
    tracker.Validate();
    mesh.Validate();
    fragments.Validate();
    gravity.Validate();
}

nlohmann::json Reconstructor::Options::ToJson() const {
    return {{"tracker", tracker.ToJson()},
            {"use_fragments", use_fragments},
            {"fragments", fragments.ToJson()},
            {"mesh", mesh.ToJson()},
            {"world_frame", WorldFrameName(world_frame)},
            {"gravity", gravity.ToJson()}};
}

double Reconstructor::Summary::FpsTrackIntegrate() const {
    const double t = seconds.track + seconds.integrate + seconds.raycast;
    return t > 0 ? static_cast<double>(frames) / t : 0.0;
}

std::string Reconstructor::Summary::BriefReport() const {
    std::ostringstream s;
    s << frames << " frames (" << dropped.size() << " dropped), " << Fragments() << " fragments, "
      << mesh.vertices << " vertices, " << FpsTrackIntegrate() << " fps tracking+integration";
    return s.str();
}

nlohmann::json Reconstructor::Summary::ToJson() const {
    nlohmann::json rows = nlohmann::json::array();
    for (const FrameResult& r : frames_tracked)
        rows.push_back({r.tracked ? 1 : 0, r.icp.inliers, r.icp.valid_pixels,
                        std::round(r.icp.rmse * 1e5) / 100.0, r.icp.degenerate_directions,
                        std::round(r.icp.min_eigen_ratio * 1e4) / 1e4, r.velocity_limited ? 1 : 0,
                        r.icp.message});
    nlohmann::json graph = pose_graph.ToJson();
    graph["used"] = fragments_used;
    graph["skipped_track_lost"] = fragments_skipped_track_lost;
    graph["fragments"] = Fragments();
    nlohmann::json world = {{"mode", WorldFrameName(world_frame)}};
    if (gravity) world.update(gravity->ToJson());
    nlohmann::json mesh_json = mesh.ToJson();
    mesh_json["colour"] = false;
    return {{"tracking",
             {{"columns",
               {"tracked", "inliers", "valid_pixels", "rmse_mm", "degenerate_directions_held",
                "min_eigen_ratio", "velocity_limited", "message"}},
              {"frames", rows}}},
            {"pose_graph", graph},
            {"mesh", mesh_json},
            {"method",
             fragments_used
                 ? "frame-to-model ICP; fragments, ICP odometry and verified loop closures "
                   "(pose_graph), line-process pose graph, multi-scale ICP refinement, "
                   "re-integration"
                 : "frame-to-model point-to-plane ICP against the ray-cast TSDF (one fragment)"},
            {"world_frame", world},
            {"fps_track_integrate", FpsTrackIntegrate()},
            {"seconds",
             {{"read_depth", seconds.read_depth},
              {"track", seconds.track},
              {"integrate", seconds.integrate},
              {"raycast", seconds.raycast},
              {"fragments", seconds.fragments},
              {"registration_pose_graph", seconds.registration_pose_graph},
              {"reintegrate", seconds.reintegrate},
              {"mesh", seconds.mesh},
              {"world_frame", seconds.world_frame}}}};
}

Reconstructor::Reconstructor(const Options& options, const Intrinsics& intrinsics)
    : options_(options), intrinsics_(intrinsics), tracker_(options.tracker, intrinsics) {
    options_.Validate();
    summary_.tracking_level = tracker_.tracking_level();
    summary_.world_frame = options_.world_frame;
}

Reconstructor::~Reconstructor() = default;

const Reconstructor::Summary& Reconstructor::Run(const DepthFrames& frames,
                                                 const Progress& progress) {
    TrackFrames(frames, progress);
    RegisterFragments(progress);
    Reintegrate(frames, progress);
    ExtractMesh();
    AlignToWorld();
    return summary_;
}

void Reconstructor::TrackFrames(const DepthFrames& frames, const Progress& progress) {
    const int64_t n = frames.size();
    summary_.frames = n;
    use_fragments_ = options_.use_fragments && n > options_.fragments.frames_per_fragment;
    Seconds& t = summary_.seconds;
    std::vector<int64_t> order(static_cast<size_t>(n));
    std::iota(order.begin(), order.end(), int64_t{0});
    ReadAhead reader(frames, std::move(order));
    for (int64_t k = 0; k < n; ++k) {
        core::Stopwatch clock;
        const DepthImage depth = reader.Next();
        t.read_depth += clock.Seconds();
        const FrameResult r = tracker_.Process(depth);
        t.track += r.seconds_track;
        t.integrate += r.seconds_integrate;
        t.raycast += r.seconds_raycast;
        poses_.push_back(r.pose);
        summary_.frames_tracked.push_back(r);
        if (!r.integrated) summary_.dropped.push_back(k);
        if (use_fragments_) AddToFragment(k, depth, r);
        if (progress) progress(Step::kTrack, k + 1, n);
    }
}

void Reconstructor::AddToFragment(int64_t index, const DepthImage& depth,
                                  const FrameResult& frame) {
    core::Stopwatch clock;
    if (index % options_.fragments.frames_per_fragment == 0) {
        CloseFragment();
        TsdfConfig config = options_.tracker.tsdf;
        config.voxel_size = options_.fragments.fragment_voxel;
        config.truncation = 0;
        fragment_ = std::make_unique<TsdfVolume>(config);
        fragment_origins_.push_back(frame.pose);
    }
    if (frame.integrated)
        fragment_->Integrate(depth, intrinsics_, fragment_origins_.back().inverse() * frame.pose);
    summary_.seconds.fragments += clock.Seconds();
}

void Reconstructor::CloseFragment() {
    if (!fragment_) return;
    MeshSummary ms;
    MeshCleanupConfig mc;
    mc.min_component_triangles = 50;
    fragment_clouds_.push_back(recon::ExtractMesh(*fragment_, mc, ms));
    fragment_.reset();
}

void Reconstructor::RegisterFragments(const Progress& progress) {
    // A track lost for over a fifth of the frames cannot be repaired by registering fragments
    // (and Open3D 0.16's FPFH crashes on such fragments): keep the tracked trajectory.
    const bool track_lost =
        static_cast<double>(summary_.dropped.size()) > 0.2 * static_cast<double>(summary_.frames);
    summary_.fragments_skipped_track_lost = track_lost && options_.use_fragments;
    if (use_fragments_ && track_lost) {
        fragment_.reset();
        use_fragments_ = false;
    }
    summary_.fragments_used = use_fragments_;
    if (!use_fragments_) return;
    core::Stopwatch clock;
    CloseFragment();
    summary_.seconds.fragments += clock.Lap();
    const auto count = static_cast<int64_t>(fragment_clouds_.size());
    if (progress) progress(Step::kRegister, 0, count);
    const auto optimised = OptimiseFragmentPoses(fragment_clouds_, fragment_origins_,
                                                 options_.fragments, summary_.pose_graph);
    if (progress) progress(Step::kRegister, count, count);
    const auto fpf = static_cast<size_t>(options_.fragments.frames_per_fragment);
    for (size_t k = 0; k < poses_.size(); ++k) {
        const size_t f = k / fpf;
        poses_[k] = Orthonormalised(optimised[f] * fragment_origins_[f].inverse() * poses_[k]);
    }
    summary_.seconds.registration_pose_graph = clock.Seconds();
}

void Reconstructor::Reintegrate(const DepthFrames& frames, const Progress& progress) {
    if (!use_fragments_) return;
    core::Stopwatch clock;
    final_volume_ = std::make_unique<TsdfVolume>(options_.tracker.tsdf);
    std::vector<int64_t> fused;
    for (int64_t k = 0; k < summary_.frames; ++k)
        if (summary_.frames_tracked[static_cast<size_t>(k)].integrated) fused.push_back(k);
    ReadAhead reader(frames, fused);
    for (int64_t k = 0; k < summary_.frames; ++k) {
        if (summary_.frames_tracked[static_cast<size_t>(k)].integrated)
            final_volume_->Integrate(reader.Next(), intrinsics_, poses_[static_cast<size_t>(k)]);
        if (progress) progress(Step::kReintegrate, k + 1, summary_.frames);
    }
    summary_.seconds.reintegrate = clock.Seconds();
}

void Reconstructor::ExtractMesh() {
    core::Stopwatch clock;
    mesh_ = recon::ExtractMesh(final_volume_ ? *final_volume_ : tracker_.volume(), options_.mesh,
                               summary_.mesh);
    summary_.seconds.mesh = clock.Seconds();
}

void Reconstructor::AlignToWorld() {
    core::Stopwatch clock;
    if (options_.world_frame == WorldFrame::kGravity) {
        // From the mesh and the poses of the frames fused into it.
        std::vector<Eigen::Isometry3d> used;
        for (size_t k = 0; k < poses_.size(); ++k)
            if (summary_.frames_tracked[k].integrated) used.push_back(poses_[k]);
        const GravityFrame g = EstimateGravityFrame(mesh_, used, options_.gravity);
        TransformRigid(mesh_, g.world_from_input);
        for (auto& p : poses_) p = Orthonormalised(g.world_from_input * p);
        summary_.gravity = g;
        summary_.world_from_tracking = g.world_from_input;
    }
    summary_.seconds.world_frame = clock.Seconds();
}

}  // namespace utto::recon

#pragma once
// Depth-only reconstruction of one sequence (docs/method.md §1), one method per step:
// frame-to-model tracking that also fuses fragments, fragment registration and the pose graph,
// re-integration with the optimised trajectory, meshing, and the gravity-aligned world frame.
// Frames come in through DepthFrames (the readers live in utto_recon_io); nothing here reads or
// writes files.

#include <Eigen/Geometry>
#include <cstdint>
#include <functional>
#include <memory>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <vector>

#include "utto/core/types.hpp"
#include "utto/recon/camera.hpp"
#include "utto/recon/dense_tracker.hpp"
#include "utto/recon/fragment_registration.hpp"
#include "utto/recon/gravity_frame.hpp"
#include "utto/recon/mesh_extraction.hpp"

namespace utto::recon {

/// Random access to the depth frames of a sequence (metres, the size of its intrinsics).
class DepthFrames {
  public:
    virtual ~DepthFrames() = default;
    [[nodiscard]] virtual int64_t size() const = 0;
    /// Frame `index` in [0, size()); called once per frame while tracking, again to re-integrate,
    /// one call at a time but on a thread of the reconstructor's own (it reads one frame ahead).
    [[nodiscard]] virtual DepthImage Load(int64_t index) const = 0;
};

/// The frame of the mesh and the poses a reconstruction returns.
enum class WorldFrame {
    kGravity,      ///< Z up, floor at z = 0, walls along X and Y, from the mesh (gravity_frame.hpp)
    kFirstCamera,  ///< the tracking frame: the first camera at the origin, OpenCV axes
};
/// "gravity" or "first-camera".
std::string WorldFrameName(WorldFrame frame);
/// The inverse of WorldFrameName; throws ConfigError naming reconstruct.world_frame.
WorldFrame ParseWorldFrame(const std::string& name);

class Reconstructor {
  public:
    struct Options {
        TrackerConfig tracker;
        bool use_fragments = true;  ///< fragments + pose graph + re-integration when > 1 fragment
        FragmentConfig fragments;
        MeshCleanupConfig mesh;
        WorldFrame world_frame = WorldFrame::kGravity;
        GravityFrameConfig gravity;

        /// Throws ConfigError naming the field and bound.
        void Validate() const;
        /// The fields for run records (each config's own ToJson nested).
        [[nodiscard]] nlohmann::json ToJson() const;
    };

    struct Seconds {
        double read_depth = 0, track = 0, integrate = 0, raycast = 0, fragments = 0;
        double registration_pose_graph = 0, reintegrate = 0, mesh = 0, world_frame = 0;
    };

    struct Summary {
        int64_t frames = 0;
        std::vector<int64_t> dropped;  ///< frames (0-based, in input order) lost and not fused
        std::vector<FrameResult> frames_tracked;    ///< each frame's tracking, before registration
        int tracking_level = 0;                     ///< pyramid level the tracker runs on
        bool fragments_used = false;                ///< the trajectory comes from the pose graph
        bool fragments_skipped_track_lost = false;  ///< fragments asked for, the track too broken
        PoseGraphSummary pose_graph;
        MeshSummary mesh;
        WorldFrame world_frame = WorldFrame::kGravity;
        std::optional<GravityFrame> gravity;  ///< with WorldFrame::kGravity
        Eigen::Isometry3d world_from_tracking = Eigen::Isometry3d::Identity();
        Seconds seconds;

        [[nodiscard]] int Fragments() const { return fragments_used ? pose_graph.fragments : 1; }
        /// Frames per second of tracking, integration and ray casting together.
        [[nodiscard]] double FpsTrackIntegrate() const;
        /// "300 frames (0 dropped), 3 fragments, 812345 vertices, 28.1 fps tracking+integration".
        [[nodiscard]] std::string BriefReport() const;
        /// Run-record sections: tracking, pose_graph, mesh, method, world_frame (without its
        /// matrix), fps_track_integrate and seconds (without a total).
        [[nodiscard]] nlohmann::json ToJson() const;
    };

    /// The long steps' progress, `progress(step, done, total)`: after each tracked frame
    /// (kTrack, frames), before and after fragment registration (kRegister, fragments) and
    /// after each frame fused again (kReintegrate, frames).
    enum class Step { kTrack, kRegister, kReintegrate };
    using Progress = std::function<void(Step step, int64_t done, int64_t total)>;

    /// Throws ConfigError for invalid options or intrinsics.
    Reconstructor(const Options& options, const Intrinsics& intrinsics);
    ~Reconstructor();

    /// All steps in order on `frames`; the outcome is also in summary(), poses() and mesh().
    const Summary& Run(const DepthFrames& frames, const Progress& progress = {});

    /// Step 1: tracks and fuses every frame, and fuses each run of frames_per_fragment frames
    /// into a fragment of its own.
    void TrackFrames(const DepthFrames& frames, const Progress& progress = {});
    /// Step 2: registers the fragments, optimises the pose graph and moves every pose with its
    /// fragment (skipped for one fragment, or when over a fifth of the frames were lost).
    void RegisterFragments(const Progress& progress = {});
    /// Step 3: fuses the fused frames again at the optimised poses into one TSDF (with fragments).
    void Reintegrate(const DepthFrames& frames, const Progress& progress = {});
    /// Step 4: the mesh of the final TSDF.
    void ExtractMesh();
    /// Step 5: maps the mesh and the poses into the world frame.
    void AlignToWorld();

    [[nodiscard]] const Summary& summary() const { return summary_; }
    /// Camera-to-world poses, one per frame (lost frames: the prediction).
    [[nodiscard]] const std::vector<Eigen::Isometry3d>& poses() const { return poses_; }
    [[nodiscard]] const core::Scene& mesh() const { return mesh_; }

  private:
    void AddToFragment(int64_t index, const DepthImage& depth, const FrameResult& frame);
    void CloseFragment();

    Options options_;
    Intrinsics intrinsics_;
    DenseTracker tracker_;
    Summary summary_;
    std::vector<Eigen::Isometry3d> poses_;
    bool use_fragments_ = false;
    std::unique_ptr<TsdfVolume> fragment_;  ///< the fragment being fused
    std::vector<core::Scene> fragment_clouds_;
    std::vector<Eigen::Isometry3d> fragment_origins_;
    std::unique_ptr<TsdfVolume> final_volume_;  ///< re-integrated; else the tracker's volume
    core::Scene mesh_;
};

}  // namespace utto::recon

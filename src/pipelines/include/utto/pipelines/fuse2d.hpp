#pragma once
// `utto fuse2d`: a 2D model's per-pixel results along a depth sequence, fused onto a depth-only
// map as OpenScene's 2D fusion does. Each vertex is projected into each frame; it is kept where it
// lands inside the border and its depth agrees with the frame's own depth within a relative
// tolerance (the occlusion test runs against the measured depth, not the mesh), and the features
// of the frames that keep it are averaged (or their labels voted). Vertices no frame keeps are
// unseen: label -1, never guessed. `--utto` refines the fused result with UTTO, the frames taking
// the place of the test-time views (docs/fusion.md).

#include <Eigen/Core>
#include <functional>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "utto/core/refine.hpp"
#include "utto/core/types.hpp"
#include "utto/eval/label_set.hpp"
#include "utto/recon/camera.hpp"
#include "utto/recon/io/depth_sequence.hpp"

namespace utto::pipelines {

/// The projection and visibility rule of one frame.
struct FusionOptions {
    int width = 0, height = 0;      ///< the 2D inputs' size (pixels); 0 x 0: not known yet
    int border = 10;                ///< pixels of the 2D input ignored along each side
    double depth_tolerance = 0.25;  ///< kept when |z - depth| <= tolerance x depth
    void Validate() const;
};

/// For every vertex of `positions` (scene frame), the row-major pixel of the width x height 2D
/// input it projects to in the frame, or -1 where the frame does not keep it: behind the camera,
/// outside the border, no valid depth at its pixel, or farther from the measured depth than the
/// tolerance. `camera_to_scene` maps the camera's OpenCV axes into the scene; `intrinsics` are the
/// depth image's. The depth is read at the pixel of the depth image nearest the projection.
void FramePixels(const core::Points3f& positions, const Eigen::Matrix4d& camera_to_scene,
                 const recon::DepthImage& depth, const recon::Intrinsics& intrinsics,
                 const FusionOptions& options, std::vector<int32_t>* pixel);

/// Label votes of 2D label maps: per vertex and class, the frames that kept the vertex with that
/// class at its pixel (pixels of value `none` do not vote).
class LabelFusion {
  public:
    LabelFusion(int64_t vertices, int classes);
    /// Adds one frame: `pixel` from FramePixels, `labels` the frame's class indices (row-major).
    void Add(const std::vector<int32_t>& pixel, const uint16_t* labels, uint16_t none = 65535);
    [[nodiscard]] int64_t vertices() const { return n_; }
    [[nodiscard]] int classes() const { return c_; }
    [[nodiscard]] const std::vector<int32_t>& votes() const { return votes_; }  ///< V x C
    [[nodiscard]] const std::vector<int32_t>& views() const {
        return views_;
    }  ///< frames keeping v

  private:
    int64_t n_;
    int c_;
    std::vector<int32_t> votes_, views_;
};

/// Feature sums of 2D feature maps (H x W x d float32 in the text encoder's space), and per vertex
/// and class how many of the frames that kept it predict that class at its pixel (argmax of the
/// cosine to the class prototypes): the frames' agreement.
class FeatureFusion {
  public:
    /// `prototypes`: C x d unit rows.
    FeatureFusion(int64_t vertices, const core::MatrixXfR& prototypes);
    /// Adds one frame: `pixel` from FramePixels, `features` the frame's pixels x d values.
    void Add(const std::vector<int32_t>& pixel, const float* features, int64_t pixels);
    [[nodiscard]] const std::vector<int32_t>& views() const { return views_; }
    /// H-bar (the mean of the kept frames' features; 0 where unseen), Y = softmax(tau cos(H-bar,
    /// T)), and rho = (the share of the frames whose own argmax is Y's) x max Y: the agreement
    /// reliability of METHOD §2.1 with the frames as the views; 0 where unseen.
    [[nodiscard]] core::TtaResult Finish(double tau) const;

  private:
    int64_t n_;
    core::MatrixXfR prototypes_;
    core::MatrixXfR sums_;
    std::vector<int32_t> votes_, views_;
};

struct Fuse2dConfig {
    std::string scene;   ///< mesh or point cloud PLY (its vertices are fused)
    std::string frames;  ///< a depth sequence in any layout `utto reconstruct` reads
    recon::io::DepthFormat format = recon::io::DepthFormat::kAuto;
    recon::io::SequenceOverrides overrides;
    /// TUM trajectory (camera-to-scene, matched to the frames by timestamp), e.g. a
    /// reconstruction's trajectory.txt; empty: the dataset's poses (mapped into a
    /// reconstruction's frame by the run.json beside the scene, when there is one).
    std::string trajectory;
    std::string pixel_features;         ///< pattern with {n}: H x W x d float32 .npy per frame
    std::string pixel_labels;           ///< pattern with {n}: 16-bit PNG of class indices per frame
    std::string classes = "scannet20";  ///< built-in label set | class-list FILE | "a,b,c"
    eval::LabelSet label_set;           ///< when it has classes, used instead of `classes`
    std::string text_encoder = "builtin";
    std::string templates = "clip80";  ///< single|clip7|clip80|FILE
    FusionOptions fusion;              ///< 0 x 0: the first 2D input's size
    int every = 1;                     ///< every K-th frame
    /// Where a mesh vertex is sampled: this share of the way to the mean centroid of its faces, so
    /// that a vertex on the border of two objects reads its own face (0: at the vertex, as
    /// OpenScene; point clouds always are).
    double sample_inside = 0.5;
    bool utto = false;  ///< refine the fused result with UTTO
    core::RefineOptions refine;
    std::string out_dir;
    int threads = 0;
    std::string command_line;
    std::function<void(const std::string&)> progress;
    /// Throws ConfigError naming the flag.
    void Validate() const;
    [[nodiscard]] nlohmann::json ToJson() const;
};

struct Fuse2dReport {
    int64_t vertices = 0;
    int64_t frames_used = 0, frames_without_pose = 0;
    double unseen_fraction = 0.0;
    double mean_views = 0.0;
    double read_s = 0, fuse_s = 0, refine_s = 0, write_s = 0;
    std::string out_dir;
};

/// The points a scene's vertices are sampled at: each mesh vertex moved `inside` of the way
/// towards the mean of its faces' centroids (on its own surface); a point cloud's points as they
/// are.
core::Points3f SamplePoints(const core::Scene& scene, double inside);

/// The 2D input file of frame `index` for a pattern ({n} replaced by the index).
std::string FramePath(const std::string& pattern, int64_t index);

/// Runs the fusion and writes OUT/labels.ply (label -1 and views 0 where unseen), views.npy,
/// probs.npy (features, or --utto), unary.npy (likewise), labels_palette.ply, labels_top.png and
/// run.json, staged: nothing is written on error.
Fuse2dReport RunFuse2d(const Fuse2dConfig& config);

}  // namespace utto::pipelines

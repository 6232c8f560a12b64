#include "utto/pipelines/fuse2d.hpp"

#include <tbb/parallel_for.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>

#include "utto/core/error.hpp"
#include "utto/core/normals.hpp"
#include "utto/core/stopwatch.hpp"
#include "utto/core/tta.hpp"
#include "utto/io/atomic_file.hpp"
#include "utto/io/npy.hpp"
#include "utto/io/ply.hpp"
#include "utto/io/provenance.hpp"
#include "utto/models/prompt_templates.hpp"
#include "utto/models/text_encoder.hpp"
#include "utto/pipelines/segment.hpp"
#include "utto/pipelines/threading.hpp"
#include "utto/recon/io/ground_truth.hpp"
#include "utto/recon/io/png16.hpp"
#include "utto/render/top_view.hpp"

namespace utto::pipelines {
namespace fs = std::filesystem;

void FusionOptions::Validate() const {
    const bool sized = width != 0 || height != 0;  // 0 x 0: not known yet
    if (sized && (width <= 0 || height <= 0))
        throw core::ConfigError("--resolution: expected WxH with both > 0, got " +
                                std::to_string(width) + "x" + std::to_string(height));
    if (border < 0 || (sized && 2 * border >= std::min(width, height)))
        throw core::ConfigError("--border " + std::to_string(border) + ": must be >= 0" +
                                (sized ? " and leave pixels inside a " + std::to_string(width) +
                                             "x" + std::to_string(height) + " image"
                                       : std::string()));
    if (!(depth_tolerance > 0.0 && depth_tolerance <= 10.0))
        throw core::ConfigError("--depth-tolerance " + std::to_string(depth_tolerance) +
                                ": must be in (0, 10] (a share of the depth)");
}

void FramePixels(const core::Points3f& positions, const Eigen::Matrix4d& camera_to_scene,
                 const recon::DepthImage& depth, const recon::Intrinsics& k, const FusionOptions& o,
                 std::vector<int32_t>* pixel) {
    const int64_t n = positions.rows();
    pixel->assign(static_cast<size_t>(n), -1);
    if (depth.width != k.width || depth.height != k.height)
        throw core::Error("FramePixels: a " + std::to_string(depth.width) + "x" +
                          std::to_string(depth.height) + " depth image for " +
                          std::to_string(k.width) + "x" + std::to_string(k.height) + " intrinsics");
    const Eigen::Matrix3d r_cs = camera_to_scene.topLeftCorner<3, 3>().transpose();
    const Eigen::Vector3d t_cs = -r_cs * camera_to_scene.topRightCorner<3, 1>();
    const double su = static_cast<double>(o.width) / k.width;
    const double sv = static_cast<double>(o.height) / k.height;
    tbb::parallel_for(
        tbb::blocked_range<int64_t>(0, n, 4096), [&](const tbb::blocked_range<int64_t>& range) {
            for (int64_t v = range.begin(); v != range.end(); ++v) {
                const Eigen::Vector3d p = r_cs * positions.row(v).cast<double>().transpose() + t_cs;
                if (!(p.z() > 1e-6)) continue;
                const double u0 = k.fx * p.x() / p.z() + k.cx;
                const double v0 = k.fy * p.y() / p.z() + k.cy;
                // The 2D input covers the depth image's extent [-0.5, W - 0.5] at its own size.
                const double iu = std::floor((u0 + 0.5) * su), iv = std::floor((v0 + 0.5) * sv);
                if (iu < o.border || iu >= o.width - o.border || iv < o.border ||
                    iv >= o.height - o.border)
                    continue;
                const auto du = static_cast<int>(std::lround(u0));
                const auto dv = static_cast<int>(std::lround(v0));
                if (du < 0 || du >= k.width || dv < 0 || dv >= k.height) continue;
                const double d = depth.At(du, dv);
                if (!(d > 0.0) || std::abs(p.z() - d) > o.depth_tolerance * d) continue;
                (*pixel)[static_cast<size_t>(v)] =
                    static_cast<int32_t>(iv) * o.width + static_cast<int32_t>(iu);
            }
        });
}

LabelFusion::LabelFusion(int64_t vertices, int classes)
    : n_(vertices),
      c_(classes),
      votes_(static_cast<size_t>(vertices) * static_cast<size_t>(classes), 0),
      views_(static_cast<size_t>(vertices), 0) {
    if (classes <= 0 || classes >= 65535)
        throw core::Error("LabelFusion: " + std::to_string(classes) + " classes");
}

void LabelFusion::Add(const std::vector<int32_t>& pixel, const uint16_t* labels, uint16_t none) {
    if (static_cast<int64_t>(pixel.size()) != n_)
        throw core::Error("LabelFusion: pixels for " + std::to_string(pixel.size()) +
                          " vertices, expected " + std::to_string(n_));
    tbb::parallel_for(int64_t{0}, n_, [&](int64_t v) {
        const int32_t p = pixel[static_cast<size_t>(v)];
        if (p < 0) return;
        const uint16_t l = labels[p];
        if (l == none) return;
        if (l >= c_) throw core::Error("LabelFusion: class index " + std::to_string(l));
        ++votes_[static_cast<size_t>(v) * static_cast<size_t>(c_) + l];
        ++views_[static_cast<size_t>(v)];
    });
}

FeatureFusion::FeatureFusion(int64_t vertices, const core::MatrixXfR& prototypes)
    : n_(vertices),
      prototypes_(prototypes),
      sums_(core::MatrixXfR::Zero(vertices, prototypes.cols())),
      votes_(static_cast<size_t>(vertices) * static_cast<size_t>(prototypes.rows()), 0),
      views_(static_cast<size_t>(vertices), 0) {}

void FeatureFusion::Add(const std::vector<int32_t>& pixel, const float* features, int64_t pixels) {
    if (static_cast<int64_t>(pixel.size()) != n_)
        throw core::Error("FeatureFusion: pixels for " + std::to_string(pixel.size()) +
                          " vertices, expected " + std::to_string(n_));
    const int64_t d = prototypes_.cols(), c = prototypes_.rows();
    // Each used pixel's own prediction, once: argmax_c cos(f, t_c) (the prototypes are unit rows,
    // so the argmax of the dot products; a zero feature predicts nothing).
    std::vector<int32_t> used;
    std::vector<int32_t> slot(static_cast<size_t>(pixels), -1);
    for (const int32_t p : pixel) {
        if (p < 0) continue;
        if (p >= pixels) throw core::Error("FeatureFusion: pixel " + std::to_string(p));
        if (slot[static_cast<size_t>(p)] < 0) {
            slot[static_cast<size_t>(p)] = static_cast<int32_t>(used.size());
            used.push_back(p);
        }
    }
    std::vector<int32_t> predicted(used.size(), -1);
    using ConstMap = Eigen::Map<const Eigen::Matrix<float, 1, Eigen::Dynamic>>;
    tbb::parallel_for(size_t{0}, used.size(), [&](size_t i) {
        const ConstMap f(features + static_cast<int64_t>(used[i]) * d, d);
        if (f.squaredNorm() == 0.0f) return;
        Eigen::Index best = 0;
        (prototypes_ * f.transpose()).maxCoeff(&best);
        predicted[i] = static_cast<int32_t>(best);
    });
    tbb::parallel_for(int64_t{0}, n_, [&](int64_t v) {
        const int32_t p = pixel[static_cast<size_t>(v)];
        if (p < 0) return;
        sums_.row(v) += ConstMap(features + static_cast<int64_t>(p) * d, d);
        const int32_t cls = predicted[static_cast<size_t>(slot[static_cast<size_t>(p)])];
        if (cls >= 0) ++votes_[static_cast<size_t>(v * c + cls)];
        ++views_[static_cast<size_t>(v)];
    });
}

core::TtaResult FeatureFusion::Finish(double tau) const {
    core::TtaResult r;
    r.mean_embedding = sums_;
    const int64_t c = prototypes_.rows();
    for (int64_t v = 0; v < n_; ++v) {
        const int32_t k = views_[static_cast<size_t>(v)];
        if (k > 0) r.mean_embedding.row(v) /= static_cast<float>(k);
    }
    r.unary = core::CosineSoftmax(r.mean_embedding, prototypes_, tau);
    r.reliability.assign(static_cast<size_t>(n_), 0.0f);
    r.view_agreement.assign(static_cast<size_t>(n_), 0.0f);
    for (int64_t v = 0; v < n_; ++v) {
        const int32_t k = views_[static_cast<size_t>(v)];
        if (k == 0) continue;
        Eigen::Index best = 0;
        const float top = r.unary.row(v).maxCoeff(&best);
        const float agree =
            static_cast<float>(votes_[static_cast<size_t>(v * c + best)]) / static_cast<float>(k);
        r.view_agreement[static_cast<size_t>(v)] = agree;
        r.reliability[static_cast<size_t>(v)] = agree * top;
    }
    return r;
}

std::string FramePath(const std::string& pattern, int64_t index) {
    const auto at = pattern.find("{n}");
    if (at == std::string::npos) return pattern;
    return pattern.substr(0, at) + std::to_string(index) + pattern.substr(at + 3);
}

void Fuse2dConfig::Validate() const {
    if (scene.empty()) throw core::ConfigError("--scene: required");
    if (frames.empty()) throw core::ConfigError("--frames: required");
    if (out_dir.empty()) throw core::ConfigError("--out: required");
    if (pixel_features.empty() == pixel_labels.empty())
        throw core::ConfigError("give exactly one of --pixel-features and --pixel-labels");
    const std::string& pattern = pixel_features.empty() ? pixel_labels : pixel_features;
    const char* flag = pixel_features.empty() ? "--pixel-labels" : "--pixel-features";
    if (pattern.find("{n}") == std::string::npos)
        throw core::ConfigError(std::string(flag) + " '" + pattern +
                                "': expected a pattern with {n} (the frame index)");
    if (every < 1) throw core::ConfigError("--every " + std::to_string(every) + ": must be >= 1");
    fusion.Validate();
    if (!(sample_inside >= 0.0 && sample_inside < 1.0))
        throw core::ConfigError("sample_inside " + std::to_string(sample_inside) +
                                ": must be in [0, 1)");
    refine.Validate();
}

nlohmann::json Fuse2dConfig::ToJson() const {
    nlohmann::json j = {{"input", pixel_features.empty() ? "labels" : "features"},
                        {"resolution", {fusion.width, fusion.height}},
                        {"border", fusion.border},
                        {"depth_tolerance", fusion.depth_tolerance},
                        {"every", every},
                        {"sample_inside", sample_inside},
                        {"utto", utto},
                        {"threads", threads}};
    if (!pixel_features.empty()) {
        j["text_encoder"] = text_encoder;
        j["templates"] = templates;
    }
    if (utto) j["refine"] = refine.ToJson();
    return j;
}

namespace {

/// The scene's geometry: positions, the file's normals when it has them, faces.
core::Scene ReadScene(const std::string& path) {
    const core::Scene in = ReadScenePly(path);
    core::Scene g;
    g.positions = in.positions;
    g.faces = in.faces;
    if (in.HasNormals() && in.normals.allFinite()) g.normals = in.normals;
    return g;
}

/// The reconstruction record beside a scene (`utto reconstruct`'s run.json next to its
/// mesh.ply), when there is one with a world frame.
std::optional<nlohmann::json> ReconstructionRecord(const std::string& scene) {
    const fs::path run = fs::path(scene).parent_path() / "run.json";
    if (fs::path(scene).filename() != "mesh.ply" || !fs::is_regular_file(run)) return std::nullopt;
    nlohmann::json doc;
    try {
        doc = io::ReadJson(run.string());
    } catch (const core::Error&) {
        return std::nullopt;
    }
    if (!doc.contains("world_frame") || !doc["world_frame"].contains("world_from_tracking") ||
        !doc.contains("frames") || !doc["frames"].contains("first"))
        return std::nullopt;
    return doc;
}

Eigen::Matrix4d MatrixFromJson(const nlohmann::json& j, const std::string& file,
                               const std::string& field) {
    Eigen::Matrix4d m;
    if (!j.is_array() || j.size() != 4)
        throw core::FileError(file, field, "expected a 4x4 matrix (4 rows of 4 numbers)");
    for (int r = 0; r < 4; ++r) {
        if (!j[r].is_array() || j[r].size() != 4)
            throw core::FileError(file, field, "expected a 4x4 matrix (4 rows of 4 numbers)");
        for (int c = 0; c < 4; ++c) m(r, c) = j[r][c].get<double>();
    }
    return m;
}

/// Camera-to-scene poses per frame of the sequence (nullopt: none), and how they were found.
std::vector<std::optional<Eigen::Matrix4d>> FramePoses(const Fuse2dConfig& cfg,
                                                       const recon::io::DepthSequence& seq,
                                                       nlohmann::json* record) {
    std::vector<std::optional<Eigen::Matrix4d>> poses(seq.NumFrames());
    if (!cfg.trajectory.empty()) {
        const auto traj = recon::io::ReadTumTrajectory(cfg.trajectory);
        if (traj.empty())
            throw core::FileError(cfg.trajectory, "poses", "the trajectory has no poses");
        // Nearest timestamp within 20 ms (a reconstruction writes each frame's own timestamp).
        std::vector<size_t> order(traj.size());
        for (size_t i = 0; i < order.size(); ++i) order[i] = i;
        std::sort(order.begin(), order.end(),
                  [&](size_t a, size_t b) { return traj[a].first < traj[b].first; });
        for (size_t f = 0; f < seq.NumFrames(); ++f) {
            const double t = seq.Timestamp(f);
            const auto it = std::lower_bound(order.begin(), order.end(), t,
                                             [&](size_t i, double x) { return traj[i].first < x; });
            double best = 0.02;
            for (auto c : {it, it == order.begin() ? it : it - 1}) {
                if (c == order.end()) continue;
                const double dt = std::abs(traj[*c].first - t);
                if (dt <= best) {
                    best = dt;
                    poses[f] = traj[*c].second;
                }
            }
        }
        (*record)["source"] = "trajectory";
        (*record)["trajectory"] = io::DescribeInput(cfg.trajectory);
        return poses;
    }
    const auto gt = recon::io::ReadGroundTruth(seq);
    for (size_t f = 0; f < gt.size() && f < poses.size(); ++f) poses[f] = gt[f];
    (*record)["source"] = "dataset";
    if (const auto rec = ReconstructionRecord(cfg.scene)) {
        const std::string run = (fs::path(cfg.scene).parent_path() / "run.json").string();
        if (rec->contains("ground_truth") &&
            (*rec)["ground_truth"].contains("mesh_alignment_matrix")) {
            // Reconstructed with --gt: the alignment that maps mesh.ply into the dataset's frame
            // (fitted over the whole trajectory), inverted.
            const Eigen::Matrix4d dataset_from_scene =
                MatrixFromJson((*rec)["ground_truth"]["mesh_alignment_matrix"], run,
                               "ground_truth.mesh_alignment_matrix");
            const Eigen::Matrix4d scene_from_dataset = dataset_from_scene.inverse();
            for (auto& p : poses)
                if (p) p = scene_from_dataset * *p;
            (*record)["mapped_by"] = run + ": inverse(ground_truth.mesh_alignment_matrix)";
            return poses;
        }
        // Else its world frame is world_from_tracking applied to the tracking frame, whose origin
        // is the camera of the first frame it used.
        const Eigen::Matrix4d world_from_tracking = MatrixFromJson(
            (*rec)["world_frame"]["world_from_tracking"], run, "world_frame.world_from_tracking");
        const auto first = (*rec)["frames"]["first"].get<int64_t>();
        if (first < 0 || first >= static_cast<int64_t>(poses.size()) ||
            !poses[static_cast<size_t>(first)])
            throw core::FileError(run, "frames.first",
                                  "frame " + std::to_string(first) +
                                      " has no dataset pose to map the dataset's frame into the "
                                      "reconstruction's; give --trajectory");
        const Eigen::Matrix4d scene_from_dataset =
            world_from_tracking * poses[static_cast<size_t>(first)]->inverse();
        for (auto& p : poses)
            if (p) p = scene_from_dataset * *p;
        (*record)["mapped_by"] = run +
                                 ": world_frame.world_from_tracking x inverse(pose of frame " +
                                 std::to_string(first) + ")";
    }
    return poses;
}

/// Reads frame `index`'s label map and checks its size and values.
recon::io::Image16 ReadLabelFrame(const std::string& path, int width, int height, int classes) {
    if (!fs::is_regular_file(path))
        throw core::FileError(path, "--pixel-labels", "missing: every frame fused needs its file");
    recon::io::Image16 img = recon::io::ReadPng16(path);
    if (img.width != width || img.height != height)
        throw core::FileError(path, "size",
                              "is " + std::to_string(img.width) + "x" + std::to_string(img.height) +
                                  ", expected " + std::to_string(width) + "x" +
                                  std::to_string(height) +
                                  " (--resolution, or the first frame's size)");
    for (size_t i = 0; i < img.pixels.size(); ++i) {
        const uint16_t l = img.pixels[i];
        if (l != 65535 && l >= classes)
            throw core::FileError(path,
                                  "pixel (" + std::to_string(i % static_cast<size_t>(width)) +
                                      ", " + std::to_string(i / static_cast<size_t>(width)) + ")",
                                  "class index " + std::to_string(l) + " beyond the " +
                                      std::to_string(classes) + " classes of --classes (0.." +
                                      std::to_string(classes - 1) + ", 65535 = none)");
    }
    return img;
}

/// Reads frame `index`'s feature map (H x W x d float32) and checks its shape.
std::vector<float> ReadFeatureFrame(const std::string& path, int width, int height, int64_t dim) {
    if (!fs::is_regular_file(path))
        throw core::FileError(path, "--pixel-features",
                              "missing: every frame fused needs its file");
    const io::NpyHeader h = io::ReadNpyHeader(path);
    if (h.shape.size() != 3 || h.shape[0] != height || h.shape[1] != width || h.shape[2] != dim) {
        std::string got;
        for (const int64_t s : h.shape) got += (got.empty() ? "" : ", ") + std::to_string(s);
        throw core::FileError(path, "shape",
                              "is (" + got + "), expected (" + std::to_string(height) + ", " +
                                  std::to_string(width) + ", " + std::to_string(dim) +
                                  "): H x W at --resolution (or the first frame's), d of the "
                                  "text encoder");
    }
    std::vector<int64_t> shape;
    std::vector<float> f = io::ReadNpyAsFloat(path, &shape);
    for (const float x : f)
        if (!std::isfinite(x)) throw core::FileError(path, "values", "contains NaN or Inf");
    return f;
}

}  // namespace

core::Points3f SamplePoints(const core::Scene& scene, double inside) {
    core::Points3f q = scene.positions;
    if (!scene.HasFaces() || inside <= 0.0) return q;
    const int64_t n = scene.NumVertices();
    core::Points3f centroid_sum = core::Points3f::Zero(n, 3);
    std::vector<int32_t> faces_of(static_cast<size_t>(n), 0);
    for (int64_t f = 0; f < scene.faces.rows(); ++f) {
        const Eigen::RowVector3f c =
            (scene.positions.row(scene.faces(f, 0)) + scene.positions.row(scene.faces(f, 1)) +
             scene.positions.row(scene.faces(f, 2))) /
            3.0f;
        for (int j = 0; j < 3; ++j) {
            centroid_sum.row(scene.faces(f, j)) += c;
            ++faces_of[static_cast<size_t>(scene.faces(f, j))];
        }
    }
    for (int64_t v = 0; v < n; ++v) {
        const int32_t k = faces_of[static_cast<size_t>(v)];
        if (k == 0) continue;
        const Eigen::RowVector3f c = centroid_sum.row(v) / static_cast<float>(k);
        q.row(v) += static_cast<float>(inside) * (c - q.row(v));
    }
    return q;
}

Fuse2dReport RunFuse2d(const Fuse2dConfig& cfg) {
    cfg.Validate();
    Fuse2dReport rep;
    auto say = [&](const std::string& s) {
        if (cfg.progress) cfg.progress(s);
    };
    const bool features = !cfg.pixel_features.empty();
    const std::string& pattern = features ? cfg.pixel_features : cfg.pixel_labels;

    // 1. Inputs, checked before anything is written.
    core::Stopwatch stage;
    const eval::LabelSet set =
        cfg.label_set.NumClasses() > 0 ? cfg.label_set : ResolveSegmentClasses(cfg.classes);
    const int classes = set.NumClasses();
    core::Scene g = ReadScene(cfg.scene);
    const int64_t n = g.NumVertices();
    const recon::io::DepthSequence seq(cfg.frames, cfg.format, cfg.overrides);
    nlohmann::json pose_record;
    const auto poses = FramePoses(cfg, seq, &pose_record);
    std::vector<int64_t> used;
    for (size_t f = 0; f < seq.NumFrames(); f += static_cast<size_t>(cfg.every)) {
        if (!poses[f]) {
            ++rep.frames_without_pose;
            continue;
        }
        used.push_back(static_cast<int64_t>(f));
        const std::string path = FramePath(pattern, static_cast<int64_t>(f));
        if (!fs::is_regular_file(path))
            throw core::FileError(
                path, features ? "--pixel-features" : "--pixel-labels",
                "missing: frame " + std::to_string(f) + " has a pose and needs its 2D file");
    }
    if (used.empty())
        throw core::FileError(cfg.frames, "poses",
                              "no frame has a pose (" + std::string(pose_record["source"]) + ")");
    FusionOptions fusion = cfg.fusion;
    const std::string first_path = FramePath(pattern, used.front());
    if (fusion.width == 0) {
        if (features) {
            const io::NpyHeader h = io::ReadNpyHeader(first_path);
            if (h.shape.size() != 3)
                throw core::FileError(first_path, "shape", "expected H x W x d (3 dimensions)");
            fusion.height = static_cast<int>(h.shape[0]);
            fusion.width = static_cast<int>(h.shape[1]);
        } else {
            const recon::io::Image16 img = recon::io::ReadPng16(first_path);
            fusion.width = img.width;
            fusion.height = img.height;
        }
    }
    fusion.Validate();
    core::MatrixXfR prototypes;
    std::vector<std::string> templates;
    if (features) {
        templates = models::ResolveTemplates(cfg.templates);
        prototypes =
            models::MakeTextEncoder(cfg.text_encoder)->Encode(set.names, templates).Prototypes();
    }
    rep.read_s = stage.Seconds();

    // 2. Fusion, frame by frame.
    stage.Restart();
    std::optional<LabelFusion> labels_fused;
    std::optional<FeatureFusion> features_fused;
    if (features)
        features_fused.emplace(n, prototypes);
    else
        labels_fused.emplace(n, classes);
    const core::Points3f samples = SamplePoints(g, cfg.sample_inside);
    std::vector<int32_t> pixel;
    RunInArena(cfg.threads, [&] {
        for (size_t i = 0; i < used.size(); ++i) {
            const int64_t f = used[i];
            if (i % 50 == 0)
                say("frame " + std::to_string(i + 1) + "/" + std::to_string(used.size()));
            const recon::DepthImage depth = seq.LoadDepth(static_cast<size_t>(f));
            FramePixels(samples, *poses[static_cast<size_t>(f)], depth, seq.intrinsics(), fusion,
                        &pixel);
            const std::string path = FramePath(pattern, f);
            if (features) {
                const std::vector<float> map =
                    ReadFeatureFrame(path, fusion.width, fusion.height, prototypes.cols());
                features_fused->Add(pixel, map.data(),
                                    static_cast<int64_t>(fusion.width) * fusion.height);
            } else {
                const recon::io::Image16 map =
                    ReadLabelFrame(path, fusion.width, fusion.height, classes);
                labels_fused->Add(pixel, map.pixels.data());
            }
        }
    });
    const std::vector<int32_t>& views = features ? features_fused->views() : labels_fused->views();
    rep.fuse_s = stage.Seconds();

    // 3. The fused prediction: Y and rho per vertex (the unary), then X (UTTO or Y itself).
    stage.Restart();
    core::TtaResult fused;
    if (features) {
        fused = features_fused->Finish(cfg.refine.tta.tau);
    } else {
        // Votes: Y = the vote shares (uniform where unseen), rho = the winner's share of the
        // frames (the frames' agreement).
        fused.unary.resize(n, classes);
        fused.reliability.assign(static_cast<size_t>(n), 0.0f);
        const auto& votes = labels_fused->votes();
        for (int64_t v = 0; v < n; ++v) {
            const int32_t k = views[static_cast<size_t>(v)];
            for (int c = 0; c < classes; ++c) {
                fused.unary(v, c) =
                    k > 0 ? static_cast<float>(votes[static_cast<size_t>(v * classes + c)]) /
                                static_cast<float>(k)
                          : 1.0f / static_cast<float>(classes);
            }
            if (k > 0) fused.reliability[static_cast<size_t>(v)] = fused.unary.row(v).maxCoeff();
        }
    }
    core::RefineResult r;
    std::vector<std::string> notes;
    if (cfg.utto) {
        core::RefineOptions ro = cfg.refine;
        if (!features && ro.adapt.eta > 0.0) {
            ro.adapt.eta = 0.0;
            notes.emplace_back(
                "label maps: no scene-adaptive prototypes (eta 0; they need features)");
        }
        ro.lambda_s = 0.0;
        notes.emplace_back("UTTO on the fused result: no E_sem (no phi)");
        if (!g.HasNormals()) {
            bool oriented = false;
            const core::NormalOrientationOptions orientation;
            g.normals = core::EstimateNormals(g.positions, g.faces, 16, &oriented, &orientation);
        }
        core::RefineInputs in;
        in.positions = &g.positions;
        in.normals = &g.normals;
        in.faces = g.HasFaces() ? &g.faces : nullptr;
        in.aggregated = &fused;
        in.prototypes = features ? &prototypes : nullptr;
        say("refining " + std::to_string(n) + " vertices");
        RunInArena(cfg.threads, [&] { r = core::Refine(in, ro); });
    } else {
        r.probs = fused.unary;
        r.unary = fused.unary;
        r.reliability = fused.reliability;
        r.labels.resize(static_cast<size_t>(n));
        r.confidence.resize(static_cast<size_t>(n));
        for (int64_t v = 0; v < n; ++v) {
            Eigen::Index best = 0;
            r.confidence[static_cast<size_t>(v)] = r.probs.row(v).maxCoeff(&best);
            r.labels[static_cast<size_t>(v)] = static_cast<int32_t>(best);
        }
    }
    rep.refine_s = stage.Seconds();

    // 4. Outputs, staged.
    stage.Restart();
    io::StagedOutputDir out(cfg.out_dir);
    core::Scene labelled;
    labelled.positions = g.positions;
    labelled.normals = g.normals;
    labelled.faces = g.faces;
    auto& label = labelled.scalars["label"];
    auto& confidence = labelled.scalars["confidence"];
    auto& uncertainty = labelled.scalars["uncertainty"];
    auto& view_count = labelled.scalars["views"];
    label.resize(static_cast<size_t>(n));
    confidence.resize(static_cast<size_t>(n));
    uncertainty.resize(static_cast<size_t>(n));
    view_count.resize(static_cast<size_t>(n));
    core::Colors3u palette(n, 3);
    int64_t unseen = 0, view_sum = 0, view_max = 0;
    std::vector<int64_t> histogram(5, 0);  // 0, 1, 2-4, 5-9, >= 10 frames
    for (int64_t v = 0; v < n; ++v) {
        const auto i = static_cast<size_t>(v);
        const int32_t k = views[i];
        view_sum += k;
        view_max = std::max<int64_t>(view_max, k);
        ++histogram[k == 0 ? 0 : k == 1 ? 1 : k < 5 ? 2 : k < 10 ? 3 : 4];
        view_count[i] = k;
        if (k == 0) {
            ++unseen;
            label[i] = -1;
            confidence[i] = 0.0;
            uncertainty[i] = 1.0;
            palette.row(v) << 128, 128, 128;
            continue;
        }
        const auto c = static_cast<size_t>(r.labels[i]);
        label[i] = set.ids[c];
        confidence[i] = r.confidence[i];
        uncertainty[i] = 1.0 - r.reliability[i];
        for (int j = 0; j < 3; ++j) palette(v, j) = set.colors[c][static_cast<size_t>(j)];
    }
    io::WritePly(out.Path("labels.ply"), labelled);
    core::Scene coloured;
    coloured.positions = g.positions;
    coloured.faces = g.faces;
    coloured.colors = palette;
    io::WritePly(out.Path("labels_palette.ply"), coloured);
    render::WriteRgbPng(out.Path("labels_top.png"),
                        render::RenderTopView(g.positions, g.faces, palette));
    io::WriteNpy(out.Path("views.npy"), views.data(), {n});
    std::vector<std::string> outputs = {"labels.ply", "labels_palette.ply", "labels_top.png",
                                        "views.npy"};
    if (features || cfg.utto) {
        io::WriteNpy(out.Path("probs.npy"), r.probs);
        io::WriteNpy(out.Path("unary.npy"), r.unary);
        outputs.emplace_back("probs.npy");
        outputs.emplace_back("unary.npy");
    }
    outputs.emplace_back("run.json");
    rep.write_s = stage.Seconds();

    rep.vertices = n;
    rep.frames_used = static_cast<int64_t>(used.size());
    rep.unseen_fraction = static_cast<double>(unseen) / static_cast<double>(n);
    rep.mean_views = static_cast<double>(view_sum) / static_cast<double>(n);
    rep.out_dir = cfg.out_dir;

    nlohmann::json doc = io::RunRecordHeader(cfg.command_line, false);
    doc["inputs"] = {{"scene", io::DescribeInput(cfg.scene)},
                     {"frames",
                      {{"path", cfg.frames},
                       {"format", recon::io::DepthFormatName(seq.format())},
                       {"files",
                        [&] {
                            nlohmann::json files = nlohmann::json::array();
                            for (const auto& f : seq.index_files())
                                files.push_back(io::DescribeInput(f));
                            return files;
                        }()}}},
                     {features ? "pixel_features" : "pixel_labels", pattern}};
    if (fs::is_regular_file(cfg.classes)) doc["inputs"]["classes"] = io::DescribeInput(cfg.classes);
    doc["streams_read"] = {"geometry", "depth", "poses", features ? "2d features" : "2d labels"};
    doc["poses"] = pose_record;
    doc["intrinsics"] = {{"fx", seq.intrinsics().fx},        {"fy", seq.intrinsics().fy},
                         {"cx", seq.intrinsics().cx},        {"cy", seq.intrinsics().cy},
                         {"width", seq.intrinsics().width},  {"height", seq.intrinsics().height},
                         {"source", seq.intrinsics_source()}};
    doc["parameters"] = cfg.ToJson();
    doc["parameters"]["resolution"] = {fusion.width, fusion.height};
    if (features) doc["parameters"]["num_templates"] = templates.size();
    doc["frames"] = {{"sequence_total", seq.NumFrames()},
                     {"used", used.size()},
                     {"without_pose", rep.frames_without_pose},
                     {"first", used.front()},
                     {"last", used.back()}};
    doc["shapes"] = {
        {"vertices", n}, {"classes", classes}, {"dim", features ? prototypes.cols() : 0}};
    doc["labelset"] = set.name;
    doc["classes"] = set.names;
    doc["class_ids"] = set.ids;
    doc["views"] = {{"unseen", unseen},
                    {"unseen_fraction", rep.unseen_fraction},
                    {"mean", rep.mean_views},
                    {"max", view_max},
                    {"histogram",
                     {{"0", histogram[0]},
                      {"1", histogram[1]},
                      {"2-4", histogram[2]},
                      {"5-9", histogram[3]},
                      {">=10", histogram[4]}}},
                    {"per_vertex", "views.npy and the labels.ply property 'views'"}};
    if (cfg.utto) {
        nlohmann::json solver = r.solve.ToJson();
        solver["simplex_deviation"] = r.simplex_deviation;
        doc["graphs"] = {{"geo_edges", r.geo_edges}, {"geo_sigma", r.geo_sigma}};
        doc["solver"] = solver;
        doc["reliability"] =
            features ? "frames' agreement: the share of the frames keeping a vertex whose own "
                       "argmax is the fused argmax, times the fused top probability"
                     : "the winning label's share of the frames keeping the vertex";
    }
    doc["time_s"] = {{"read", rep.read_s},
                     {"fuse", rep.fuse_s},
                     {"refine", rep.refine_s},
                     {"write", rep.write_s}};
    doc["notes"] = notes;
    doc["outputs"] = outputs;
    io::WriteJson(out.Path("run.json"), doc);
    out.Commit();
    return rep;
}

}  // namespace utto::pipelines

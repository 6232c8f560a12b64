#pragma once
// `utto segment`: the whole of docs/method.md §2 from a mesh or point cloud and frozen models: TTA
// views through a backbone, text prototypes from a text encoder, optional image-encoder features
// phi, then UTTO's refinement. `no_utto` is the paper's baseline (one template, identity view
// only).

#include <functional>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "utto/core/augmentation.hpp"
#include "utto/core/refine.hpp"
#include "utto/eval/label_set.hpp"

namespace utto::pipelines {

struct SegmentConfig {
    std::string scene;                  ///< mesh or point cloud PLY (normals estimated if absent)
    std::string classes = "scannet20";  ///< built-in label set | class-list FILE | "a,b,c"
    eval::LabelSet label_set;           ///< when it has classes, used instead of `classes`
    std::string out_dir;
    std::string backbone = "builtin";       ///< MakeBackbone spec
    std::string text_encoder = "builtin";   ///< MakeTextEncoder spec
    std::string image_encoder = "builtin";  ///< MakeImageEncoder spec for phi; "none" = no E_sem
    std::string phi;           ///< optional PHI.npy (V x e) instead of the image encoder
    std::string templates;     ///< single|clip7|clip80|FILE; empty: clip80 (single w/o UTTO)
    bool no_utto = false;      ///< baseline: single template, identity view, no refinement
    bool as_cloud = false;     ///< read only the vertex positions (faces and normals dropped)
    core::TtaPlanOptions tta;  ///< the M views (tta.views = M)
    core::RefineOptions refine;
    double backbone_timeout_s = 600.0;
    int threads = 0;
    std::string command_line;
    std::function<void(const std::string&)> progress;  ///< optional progress lines
    /// Throws ConfigError naming the field.
    void Validate() const;
    /// The settings (not the paths) under their names, for run records.
    [[nodiscard]] nlohmann::json ToJson() const;
};

struct SegmentReport {
    int64_t vertices = 0;
    int classes = 0;
    int views = 0;
    int templates = 0;
    bool phi_used = false;
    double read_s = 0, text_s = 0, backbone_s = 0, phi_s = 0, refine_s = 0, write_s = 0;
    core::RefineTimings timings;
    core::CgSummary solve;
    double mean_uncertainty = 0.0;
    double changed_fraction = 0.0;
    std::vector<std::string> notes;
    std::string out_dir;
};

/// Reads a scene PLY as the commands that label one do (segment, fuse2d): throws FileError naming
/// the file when it has no vertices or a non-finite position.
core::Scene ReadScenePly(const std::string& path);

/// Resolves --classes: a built-in label set name (its ids and palette), a class-list file, or an
/// inline comma-separated list (ids 0..C-1, generated palette). Throws ConfigError / FileError.
eval::LabelSet ResolveSegmentClasses(const std::string& spec);

/// Runs the segmentation and writes OUT/labels.ply, labels_palette.ply, uncertainty.ply,
/// labels_top.png, uncertainty_top.png, probs.npy, unary.npy and run.json (staged: nothing is
/// written on error).
SegmentReport RunSegment(const SegmentConfig& config);

}  // namespace utto::pipelines

#include "utto/pipelines/methods.hpp"

#include <filesystem>
#include <functional>

#include "utto/core/error.hpp"
#include "utto/pipelines/fuse2d.hpp"
#include "utto/pipelines/segment.hpp"

namespace utto::pipelines {

void MethodRegistry::Register(Method method) {
    if (method.name.empty() || method.name.find_first_of("/ \t,") != std::string::npos ||
        method.name[0] == '.' || method.name[0] == '_') {
        throw core::Error("method name '" + method.name +
                          "': must be non-empty, without '/', ',' or spaces, "
                          "and not start with '.' or '_'");
    }
    if (!method.run) throw core::Error("method " + method.name + ": no function");
    for (const auto& m : methods_) {
        if (m.name == method.name)
            throw core::Error("method " + method.name + " is registered twice");
    }
    methods_.push_back(std::move(method));
}

const Method& MethodRegistry::Find(const std::string& name) const {
    for (const auto& m : methods_) {
        if (m.name == name) return m;
    }
    std::string known;
    for (const auto& m : methods_) known += (known.empty() ? "" : ", ") + m.name;
    throw core::ConfigError("--methods: unknown method '" + name +
                            "' (registered: " + (known.empty() ? "none" : known) + ")");
}

std::vector<std::string> MethodRegistry::Names() const {
    std::vector<std::string> names;
    for (const auto& m : methods_) names.push_back(m.name);
    return names;
}

namespace {
/// A `utto segment` method: the built-in (or chosen) models and a change to the UTTO defaults.
Method SegmentMethod(const std::string& name, const std::string& description,
                     const SegmentModelSpecs& models,
                     const std::function<void(SegmentConfig&)>& change) {
    return {name, description,
            [name, models, change](const SceneInput& in, const std::string& out_dir) {
                SegmentConfig cfg;
                cfg.scene = in.geometry;
                cfg.label_set = in.label_set;
                cfg.classes = in.label_set.name;
                cfg.out_dir = out_dir;
                cfg.backbone = models.backbone;
                cfg.text_encoder = models.text_encoder;
                cfg.image_encoder = models.image_encoder;
                cfg.threads = in.threads;
                cfg.command_line = "utto run --methods " + name;
                change(cfg);
                RunSegment(cfg);
                return out_dir + "/labels.ply";
            }};
}
/// A `utto fuse2d` method: the scene's 2D inputs from models.fuse2d_inputs fused onto its
/// geometry along its own depth sequence and dataset poses (the geometry is in the dataset's
/// frame).
Method Fuse2dMethod(const std::string& name, const std::string& description,
                    const SegmentModelSpecs& models, bool utto) {
    return {name, description,
            [name, models, utto](const SceneInput& in, const std::string& out_dir) {
                namespace fs = std::filesystem;
                if (models.fuse2d_inputs.empty())
                    throw core::ConfigError("--fuse2d-inputs: required by the " + name +
                                            " method (DIR/SCENE_ID/{n}.png or {n}.npy)");
                if (in.depth.empty())
                    throw core::FileError(in.scene_id, "depth",
                                          "the scene has no depth sequence to fuse along");
                const fs::path dir = fs::path(models.fuse2d_inputs) / in.scene_id;
                Fuse2dConfig cfg;
                if (fs::is_regular_file(dir / "0.npy")) {
                    cfg.pixel_features = (dir / "{n}.npy").string();
                } else if (fs::is_regular_file(dir / "0.png")) {
                    cfg.pixel_labels = (dir / "{n}.png").string();
                } else {
                    throw core::FileError((dir / "0.png").string(), "--fuse2d-inputs",
                                          "missing: expected " + dir.string() +
                                              "/{n}.png label maps or {n}.npy feature maps");
                }
                cfg.scene = in.geometry;
                cfg.frames = in.depth;
                cfg.label_set = in.label_set;
                cfg.classes = in.label_set.name;
                cfg.text_encoder = models.text_encoder;
                cfg.utto = utto;
                cfg.out_dir = out_dir;
                cfg.threads = in.threads;
                cfg.command_line = "utto run --methods " + name;
                RunFuse2d(cfg);
                return out_dir + "/labels.ply";
            }};
}

}  // namespace

MethodRegistry BuiltinMethods(const SegmentModelSpecs& models) {
    MethodRegistry registry;
    // segment / backbone: `utto segment` on the geometry-only mesh, with and without UTTO (the
    // paper's backbone-only baseline), and the ablations of the validation table as UTTO variants.
    registry.Register(
        SegmentMethod("segment", "utto segment, UTTO defaults", models, [](SegmentConfig&) {}));
    registry.Register(SegmentMethod("backbone",
                                    "utto segment --no-utto: identity view, single template",
                                    models, [](SegmentConfig& c) { c.no_utto = true; }));
    // The same two on the scene's vertices alone (no faces, no normals): the point-cloud form.
    registry.Register(SegmentMethod("segment-cloud",
                                    "utto segment --as-cloud: the vertices as a point cloud",
                                    models, [](SegmentConfig& c) { c.as_cloud = true; }));
    registry.Register(SegmentMethod("backbone-cloud", "utto segment --no-utto --as-cloud", models,
                                    [](SegmentConfig& c) {
                                        c.no_utto = true;
                                        c.as_cloud = true;
                                    }));
    registry.Register(SegmentMethod("utto-w1", "UTTO with w = 1 (no reliability weighting)", models,
                                    [](SegmentConfig& c) { c.refine.weight.w_min = 1.0; }));
    registry.Register(SegmentMethod("utto-no-plane",
                                    "UTTO without the tangent-plane factor of E_geo", models,
                                    [](SegmentConfig& c) { c.refine.geo.plane = 0.0; }));
    registry.Register(SegmentMethod(
        "utto-all-evidence",
        "UTTO with the scene evidence from every vertex (no reliability threshold, one eta)",
        models, [](SegmentConfig& c) {
            c.refine.adapt.min_reliability = 0.0;
            c.refine.adapt.reliable_share = false;
        }));
    registry.Register(SegmentMethod("utto-eta0", "UTTO with eta = 0 (no scene-adaptive prototypes)",
                                    models, [](SegmentConfig& c) { c.refine.adapt.eta = 0.0; }));
    registry.Register(SegmentMethod("utto-single-template",
                                    "UTTO with the single template 'a {} in a scene'", models,
                                    [](SegmentConfig& c) { c.templates = "single"; }));
    registry.Register(SegmentMethod("utto-no-sem", "UTTO without E_sem (lambda_s = 0)", models,
                                    [](SegmentConfig& c) { c.refine.lambda_s = 0.0; }));
    registry.Register(SegmentMethod("utto-no-geo", "UTTO without E_geo (lambda_g = 0)", models,
                                    [](SegmentConfig& c) { c.refine.lambda_g = 0.0; }));
    // 2D-to-3D fusion of a user's 2D model (the paper's D2RGB + OpenSeg row), alone and refined.
    registry.Register(Fuse2dMethod(
        "fuse2d", "utto fuse2d: the scene's 2D inputs fused along its depth scan", models, false));
    registry.Register(Fuse2dMethod("fuse2d-utto", "utto fuse2d --utto", models, true));
    for (const int m : {1, 4, 12}) {
        registry.Register(SegmentMethod("utto-m" + std::to_string(m),
                                        "UTTO with M = " + std::to_string(m) + " views", models,
                                        [m](SegmentConfig& c) { c.tta.views = m; }));
    }
    return registry;
}

}  // namespace utto::pipelines

#include "utto/pipelines/methods.hpp"

#include "utto/core/error.hpp"
#include "utto/pipelines/segment.hpp"

namespace utto::pipelines {

void MethodRegistry::Register(Method method) {
    if (method.name.empty() || method.name.find_first_of("/ \t,") != std::string::npos ||
        method.name[0] == '.' || method.name[0] == '_') {
        throw Error("method name '" + method.name +
                    "': must be non-empty, without '/', ',' or spaces, "
                    "and not start with '.' or '_'");
    }
    if (!method.run) throw Error("method " + method.name + ": no function");
    for (const auto& m : methods_) {
        if (m.name == method.name) throw Error("method " + method.name + " is registered twice");
    }
    methods_.push_back(std::move(method));
}

const Method& MethodRegistry::Find(const std::string& name) const {
    for (const auto& m : methods_) {
        if (m.name == name) return m;
    }
    std::string known;
    for (const auto& m : methods_) known += (known.empty() ? "" : ", ") + m.name;
    throw ConfigError("--methods: unknown method '" + name +
                      "' (registered: " + (known.empty() ? "none" : known) + ")");
}

std::vector<std::string> MethodRegistry::Names() const {
    std::vector<std::string> names;
    for (const auto& m : methods_) names.push_back(m.name);
    return names;
}

MethodRegistry BuiltinMethods(const SegmentModelSpecs& models) {
    MethodRegistry registry;
    // The pipeline stages register here as they land: refine, segment, reconstruct.
    // segment / backbone: `utto segment` with the built-in models on the geometry-only mesh, with
    // and without UTTO (the paper's backbone-only baseline).
    for (const bool utto : {true, false}) {
        registry.Register(
            {utto ? "segment" : "backbone",
             utto ? "utto segment, built-in models, UTTO defaults"
                  : "utto segment --no-utto: built-in backbone, identity view, single template",
             [utto, models](const SceneInput& in, const std::string& out_dir) {
                 SegmentConfig cfg;
                 cfg.scene = in.geometry;
                 cfg.label_set = in.label_set;
                 cfg.classes = in.label_set.name;
                 cfg.out_dir = out_dir;
                 cfg.no_utto = !utto;
                 cfg.backbone = models.backbone;
                 cfg.text_encoder = models.text_encoder;
                 cfg.image_encoder = models.image_encoder;
                 cfg.threads = in.threads;
                 cfg.command_line = std::string("utto run --methods ") + (utto ? "segment" : "backbone");
                 RunSegment(cfg);
                 return out_dir + "/labels.ply";
             }});
    }
    return registry;
}

}  // namespace utto::pipelines

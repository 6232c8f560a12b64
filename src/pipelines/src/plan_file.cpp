#include "utto/pipelines/plan_file.hpp"

#include "utto/core/error.hpp"
#include "utto/io/provenance.hpp"

namespace utto::pipelines {

PlanInfo ReadPlanInfo(const std::string& path) {
    const nlohmann::json doc = io::ReadJson(path);
    PlanInfo p;
    if (!doc.contains("augmentations") || !doc["augmentations"].is_array() ||
        doc["augmentations"].empty()) {
        throw core::FileError(path, "augmentations",
                              "expected a non-empty array (write it with `utto tta-plan`)");
    }
    p.views = static_cast<int>(doc["augmentations"].size());
    for (size_t m = 0; m < doc["augmentations"].size(); ++m) {
        const auto& a = doc["augmentations"][m];
        if (!a.contains("matrix") || !a["matrix"].is_array() || a["matrix"].size() != 4) {
            throw core::FileError(path, "augmentations[" + std::to_string(m) + "].matrix",
                                  "expected a 4x4 array");
        }
    }
    if (doc.contains("vertices") && doc["vertices"].is_number_integer())
        p.vertices = doc["vertices"].get<int64_t>();
    if (doc.contains("scene") && doc["scene"].contains("crc32")) {
        if (!doc["scene"]["crc32"].is_string())
            throw core::FileError(path, "scene.crc32", "expected a string of 8 hex digits");
        p.scene_crc = doc["scene"]["crc32"].get<std::string>();
    }
    return p;
}

}  // namespace utto::pipelines

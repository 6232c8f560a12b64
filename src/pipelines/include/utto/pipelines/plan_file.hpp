#pragma once
// The fields of a `utto tta-plan` plan.json that `utto refine` reads.

#include <cstdint>
#include <string>

namespace utto::pipelines {

struct PlanInfo {
    int views = 0;
    int64_t vertices = 0;   ///< 0 when the plan does not record it
    std::string scene_crc;  ///< empty when the plan does not record it
};

/// Reads plan.json: a non-empty `augmentations` array whose entries have a 4-row `matrix`, and
/// the optional `vertices` and `scene.crc32`. Throws FileError naming the file and field.
PlanInfo ReadPlanInfo(const std::string& path);

}  // namespace utto::pipelines

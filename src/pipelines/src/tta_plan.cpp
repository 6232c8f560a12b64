#include "utto/pipelines/tta_plan.hpp"

#include <cmath>
#include <numbers>

#include "utto/core/error.hpp"
#include "utto/io/atomic_file.hpp"
#include "utto/io/ply.hpp"
#include "utto/io/provenance.hpp"

namespace utto::pipelines {

TtaPlanReport RunTtaPlan(const TtaPlanConfig& config) {
    config.plan.Validate();
    const core::Scene scene = io::ReadPly(config.scene);
    if (scene.NumVertices() == 0)
        throw core::FileError(config.scene, "element vertex", "the scene has no vertices");
    const Eigen::Vector3d center = core::PlanCenter(scene.positions);
    const std::vector<core::Augmentation> plan = core::MakeTtaPlan(config.plan, center);

    io::StagedOutputDir out(config.out_dir);
    nlohmann::json doc = io::RunRecordHeader(config.command_line, false);
    doc["scene"] = io::DescribeInput(config.scene);
    doc["vertices"] = scene.NumVertices();
    doc["views"] = config.plan.views;
    doc["seed"] = config.plan.seed;
    doc["scale_range"] = {config.plan.scale_min, config.plan.scale_max};
    doc["parameters"] = config.plan.ToJson();
    doc["center"] = {center.x(), center.y(), center.z()};
    doc["convention"] =
        "p' = M p (homogeneous, metres, Z up). Vertex order is unchanged in every view, so row v "
        "of "
        "view_{m}.npy (V x d float32) is vertex v of the scene. Mirrored views reverse face "
        "winding.";
    doc["features_pattern"] = "view_{m}.npy";
    nlohmann::json augs = nlohmann::json::array();
    for (size_t m = 0; m < plan.size(); ++m) {
        const core::Augmentation& a = plan[m];
        const std::string file = "view_" + std::to_string(m) + ".ply";
        io::WritePly(out.Path(file), core::ApplyAugmentation(scene, a));
        augs.push_back({{"index", m},
                        {"yaw", a.yaw},
                        {"yaw_deg", a.yaw * 180.0 / std::numbers::pi},
                        {"scale", a.scale},
                        {"flip", a.flip_x ? "x" : "none"},
                        {"matrix", io::MatrixToJson(a.Matrix())},
                        {"file", file}});
    }
    doc["augmentations"] = augs;
    io::WriteJson(out.Path("plan.json"), doc);
    out.Commit();
    return {config.plan.views, scene.NumVertices(), out.FinalPath("plan.json")};
}

}  // namespace utto::pipelines

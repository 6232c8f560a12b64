#include "utto/pipelines/phi_run.hpp"

#include <filesystem>
#include <sstream>

#include "utto/core/error.hpp"
#include "utto/core/stopwatch.hpp"
#include "utto/io/npy.hpp"
#include "utto/io/ply.hpp"
#include "utto/io/provenance.hpp"
#include "utto/models/image_encoder.hpp"
#include "utto/pipelines/threading.hpp"

namespace utto::pipelines {

void PhiConfig::Validate() const {
    if (scene.empty()) throw core::ConfigError("scene = '': the input PLY is required");
    if (out.empty()) throw core::ConfigError("out = '': the output .npy path is required");
    if (threads < 0)
        throw core::ConfigError("threads = " + std::to_string(threads) + ": must be >= 0");
    phi.Validate();
}

std::string PhiRunSummary::BriefReport(const std::string& out) const {
    std::ostringstream s;
    s.precision(3);
    s << "phi " << vertices << " x " << dim << ", seen "
      << (vertices > 0 ? 100.0 * seen_vertices / vertices : 0.0) << "% of vertices in " << views
      << " views, " << seconds << " s -> " << out;
    return s.str();
}

PhiRunSummary RunPhi(const PhiConfig& config) {
    config.Validate();
    const core::Stopwatch clock;
    const core::Scene scene = io::ReadPly(config.scene);  // positions and faces only: never colour
    if (scene.NumVertices() == 0)
        throw core::FileError(config.scene, "vertex", "the scene has no vertices");
    models::ImageEncoderOptions encoder_options;
    encoder_options.threads = config.threads;
    PhiResult result;
    std::string described;
    RunInArena(config.threads, [&] {
        const auto encoder = models::MakeImageEncoder(config.image_encoder, encoder_options);
        described = encoder->Describe();
        result = ComputeVertexFeatures(scene, *encoder, config.phi);
    });
    PhiRunSummary summary;
    summary.vertices = scene.NumVertices();
    summary.dim = result.phi.cols();
    summary.seen_vertices = result.seen_vertices;
    summary.views = static_cast<int>(result.poses.size());
    summary.seconds = clock.Seconds();

    nlohmann::json record = io::RunRecordHeader(config.command_line, false);
    nlohmann::json inputs = nlohmann::json::array({io::DescribeInput(config.scene)});
    const size_t colon = config.image_encoder.find(':');
    if (colon != std::string::npos &&
        std::filesystem::is_regular_file(config.image_encoder.substr(colon + 1)))
        inputs.push_back(io::DescribeInput(config.image_encoder.substr(colon + 1)));
    record["inputs"] = inputs;
    record["parameters"] = config.phi.ToJson();
    record["parameters"]["image_encoder"] = config.image_encoder;
    record["parameters"]["colormap"] = "turbo";
    record["parameters"]["splat_radius_m"] = result.splat_radius_m;  // as used (0 = median spacing)
    record["parameters"]["threads"] = config.threads;
    record["image_encoder"] = described;
    record["depth"] =
        scene.HasFaces() ? "Embree ray casting of the mesh" : "point splatting (no faces)";
    nlohmann::json poses = nlohmann::json::array();
    for (size_t v = 0; v < result.poses.size(); ++v) {
        const Eigen::Vector3d t = result.poses[v].translation();
        const Eigen::Vector3d f = result.poses[v].linear().col(2);
        poses.push_back({{"position", {t.x(), t.y(), t.z()}},
                         {"forward", {f.x(), f.y(), f.z()}},
                         {"visible_vertices", result.visible_per_view[v]}});
    }
    record["views"] = poses;
    record["output"] = {{"path", config.out},
                        {"shape", {result.phi.rows(), result.phi.cols()}},
                        {"dtype", "float32"},
                        {"layout", "vertex, feature; all-zero rows for vertices seen in no view"}};
    record["seen_vertices"] = result.seen_vertices;
    record["seconds"] = {{"total", summary.seconds},
                         {"render", result.render_seconds},
                         {"encode", result.encode_seconds},
                         {"backproject", result.backproject_seconds}};
    io::WriteNpy(config.out, result.phi);
    summary.record_path = config.out + ".json";
    io::WriteJson(summary.record_path, record);
    return summary;
}

}  // namespace utto::pipelines

#include "utto/pipelines/eval_recon.hpp"

#include <spdlog/spdlog.h>

#include <filesystem>

#include "utto/core/error.hpp"
#include "utto/io/ply.hpp"
#include "utto/io/provenance.hpp"
#include "utto/recon/mesh_cleanup.hpp"

namespace utto::pipelines {
namespace {

// An alignment of a reconstruct record (`field`): 4x4 rigid, last row 0 0 0 1.
Eigen::Isometry3d ReadAlignment(const std::string& path, const std::string& field,
                                const nlohmann::json& m) {
    if (!m.is_array() || m.size() != 4)
        throw core::FileError(path, field, "expected a 4x4 array of numbers");
    Eigen::Matrix4d a;
    for (int r = 0; r < 4; ++r) {
        if (!m[r].is_array() || m[r].size() != 4)
            throw core::FileError(path, field, "expected a 4x4 array of numbers");
        for (int c = 0; c < 4; ++c) {
            if (!m[r][c].is_number())
                throw core::FileError(path, field, "expected a 4x4 array of numbers");
            a(r, c) = m[r][c].get<double>();
        }
    }
    const Eigen::Matrix3d rot = a.topLeftCorner<3, 3>();
    if (!a.allFinite() || (rot.transpose() * rot - Eigen::Matrix3d::Identity()).norm() > 1e-6 ||
        rot.determinant() < 0 || a.row(3).cwiseAbs().sum() - 1.0 > 1e-9 || a(3, 3) != 1.0)
        throw core::FileError(
            path, field, "expected a rigid transform (rotation, translation, last row 0 0 0 1)");
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = rot;
    t.translation() = a.topRightCorner<3, 1>();
    return t;
}

}  // namespace

void EvalReconConfig::Validate() const {
    if (mesh.empty()) throw core::ConfigError("eval_recon.mesh: must be given");
    if (reference.empty()) throw core::ConfigError("eval_recon.reference: must be given");
    if (align != "auto" && align != "run" && align != "none")
        throw core::ConfigError("eval_recon.align = '" + align + "': expected auto, run or none");
    if (align == "none" && !run_record.empty())
        throw core::ConfigError(
            "eval_recon.run_record: given with align = none, which reads no record");
    metrics.Validate();
}

MeshAlignment ResolveMeshAlignment(const std::string& mesh, int64_t mesh_vertices,
                                   const std::string& align, const std::string& run_record) {
    MeshAlignment out;
    if (align == "none") {
        out.reason = "--align none: compared as written";
        return out;
    }
    const bool required = align == "run";
    const std::filesystem::path mesh_path(mesh);
    const std::string record =
        run_record.empty() ? (mesh_path.parent_path() / "run.json").string() : run_record;
    auto skip = [&](const std::string& field, const std::string& why) {
        if (required) throw core::FileError(record, field, why + " (--align run)");
        out.reason = why + ": compared as written";
        return out;
    };
    if (!std::filesystem::is_regular_file(record)) {
        if (required)
            throw core::FileError(
                record, "file",
                "missing: --align run needs the run.json of `utto reconstruct --gt`");
        out.reason = "no run.json beside the mesh: compared as written";
        return out;
    }
    const nlohmann::json doc = io::ReadJson(record);
    out.source = record;
    if (!doc.is_object() || doc.value("tool", "") != "utto" || !doc.contains("tracking") ||
        !doc.contains("mesh"))
        return skip("tool", "not a `utto reconstruct` record");
    // Found beside the mesh, the record vouches only for its own mesh.ply (mesh_gt_frame.ply, or
    // any other file, is taken as written); a record named explicitly vouches for the file given.
    if (run_record.empty()) {
        if (mesh_path.filename() != "mesh.ply")
            return skip("mesh", mesh_path.filename().string() + " is not the record's mesh.ply");
        if (!doc["mesh"].contains("vertices") || !doc["mesh"]["vertices"].is_number_integer())
            throw core::FileError(record, "mesh.vertices", "expected the mesh's vertex count");
        const int64_t recorded = doc["mesh"]["vertices"].get<int64_t>();
        if (recorded != mesh_vertices)
            return skip("mesh.vertices", "the record's mesh has " + std::to_string(recorded) +
                                             " vertices, " + mesh + " " +
                                             std::to_string(mesh_vertices) + ": not its mesh.ply");
    }
    if (!doc.contains("ground_truth") || !doc["ground_truth"].contains("alignment_matrix"))
        return skip("ground_truth.alignment_matrix",
                    "the run had no ground-truth alignment (run `utto reconstruct --gt`)");
    // mesh_alignment_matrix: the one mesh_gt_frame.ply was made with (records before it: the
    // ATE's).
    const std::string field = doc["ground_truth"].contains("mesh_alignment_matrix")
                                  ? "mesh_alignment_matrix"
                                  : "alignment_matrix";
    out.transform = ReadAlignment(record, "ground_truth." + field, doc["ground_truth"][field]);
    out.applied = true;
    out.reason = "mapped by the run's ground-truth trajectory alignment (evaluation only)";
    return out;
}

MeshAlignment ResolveMeshAlignment(const EvalReconConfig& config, int64_t mesh_vertices) {
    return ResolveMeshAlignment(config.mesh, mesh_vertices, config.align, config.run_record);
}

EvalReconResult RunEvalRecon(const EvalReconConfig& config) {
    config.Validate();
    core::Scene est = io::ReadPly(config.mesh);
    const core::Scene ref = io::ReadPly(config.reference);
    if (est.NumVertices() == 0)
        throw core::FileError(config.mesh, "vertex", "mesh has no vertices");
    if (ref.NumVertices() == 0)
        throw core::FileError(config.reference, "vertex", "mesh has no vertices");
    EvalReconResult result;
    result.alignment = ResolveMeshAlignment(config, est.NumVertices());
    if (result.alignment.applied) {
        recon::TransformRigid(est, result.alignment.transform);
        spdlog::debug("eval-recon: {} {} ({})", config.mesh, result.alignment.reason,
                      result.alignment.source);
    } else {
        spdlog::info("eval-recon: {}", result.alignment.reason);
    }
    result.metrics = recon::CompareSurfaces(est, ref, config.metrics);
    const recon::SurfaceMetrics& m = result.metrics;
    if (!result.alignment.applied && !m.scores.empty() && m.scores.back().precision < 0.1)
        spdlog::warn(
            "eval-recon: only {:.1f}% of {} lies within {:.0f} cm of {}: are they in one frame? "
            "`utto reconstruct "
            "--gt` stores the alignment in run.json and writes mesh_gt_frame.ply",
            100.0 * m.scores.back().precision, config.mesh, 100.0 * m.scores.back().threshold,
            config.reference);
    if (!config.out_json.empty()) {
        nlohmann::json doc = io::RunRecordHeader(config.command_line, false);
        doc["inputs"] = {io::DescribeInput(config.mesh), io::DescribeInput(config.reference)};
        nlohmann::json align = {{"mode", config.align},
                                {"applied", result.alignment.applied},
                                {"reason", result.alignment.reason}};
        if (!result.alignment.source.empty())
            align["record"] = io::DescribeInput(result.alignment.source);
        if (result.alignment.applied)
            align["matrix"] = io::MatrixToJson(result.alignment.transform.matrix());
        doc["alignment"] = align;
        doc["sample_spacing"] = config.metrics.sample_spacing;
        doc["samples"] = {{"mesh", m.samples_estimate}, {"reference", m.samples_reference}};
        doc["accuracy_m"] = {{"mean", m.accuracy_mean}, {"median", m.accuracy_median}};
        doc["completeness_m"] = {{"mean", m.completeness_mean}, {"median", m.completeness_median}};
        nlohmann::json scores = nlohmann::json::array();
        for (const auto& s : m.scores)
            scores.push_back({{"threshold_m", s.threshold},
                              {"precision", s.precision},
                              {"recall", s.recall},
                              {"fscore", s.fscore}});
        doc["scores"] = scores;
        io::WriteJson(config.out_json, doc);
    }
    return result;
}

}  // namespace utto::pipelines

#pragma once
// `utto eval-recon`: accuracy, completeness and F-score of a reconstructed mesh against a
// reference.
//
// `utto reconstruct` writes mesh.ply in a frame of its own (gravity-aligned from the geometry, or
// the first camera's), and a reference mesh lives in the dataset's world frame, so the two are
// compared after mapping the mesh by the trajectory alignment that `utto reconstruct --gt` stores
// in its run.json (ground_truth.mesh_alignment_matrix, the one mesh_gt_frame.ply was made with;
// ground_truth.alignment_matrix in older records; evaluation only). With `align` = "auto" that
// happens when the mesh is the mesh.ply of the run.json beside it (or `run_record`) and that
// record has an alignment; "run" requires it; "none" compares the files as they are
// (mesh_gt_frame.ply is already in the reference frame).

#include <Eigen/Geometry>
#include <string>

#include "utto/recon/surface_metrics.hpp"

namespace utto::pipelines {

struct EvalReconConfig {
    std::string mesh;
    std::string reference;
    std::string out_json;  ///< optional: write the metrics here
    std::string command_line;
    std::string align = "auto";  ///< "auto", "run" or "none"
    std::string run_record;      ///< the reconstruct run.json; empty: run.json beside the mesh
    recon::SurfaceMetricsConfig metrics;

    /// Throws ConfigError naming the field and bound.
    void Validate() const;
};

/// How the mesh was placed in the reference frame.
struct MeshAlignment {
    bool applied = false;
    std::string source;  ///< the run.json read, when one was
    std::string reason;  ///< why it was or was not applied
    Eigen::Isometry3d transform = Eigen::Isometry3d::Identity();
};

/// The alignment `config` asks for (see the header comment); throws FileError naming the run
/// record and the field when "run" cannot be honoured or the record is malformed.
MeshAlignment ResolveMeshAlignment(const EvalReconConfig& config, int64_t mesh_vertices);

/// The same for any file with vertices (`mesh`, `mesh_vertices` of them) and `align` = "auto",
/// "run" or "none". Without `run_record` the run.json beside `mesh` is read and vouches only for
/// its own mesh.ply (name and vertex count); a `run_record` named explicitly vouches for `mesh`
/// (e.g. a subsampled copy of the mesh, in the same frame).
MeshAlignment ResolveMeshAlignment(const std::string& mesh, int64_t mesh_vertices,
                                   const std::string& align, const std::string& run_record);

struct EvalReconResult {
    recon::SurfaceMetrics metrics;
    MeshAlignment alignment;
};

/// Reads both meshes (colours dropped), aligns the mesh, compares them and optionally writes a
/// JSON record.
EvalReconResult RunEvalRecon(const EvalReconConfig& config);

}  // namespace utto::pipelines

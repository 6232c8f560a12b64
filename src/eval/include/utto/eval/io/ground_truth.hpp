#pragma once
// Ground-truth readers for the datasets of the paper's Table 1 and for SynthRooms.

#include <string>
#include <vector>

#include "utto/eval/io/label_files.hpp"

namespace utto::eval::io {

/// ScanNet NYU40 ground truth: `<scene>_vh_clean_2.labels.ply` (per-vertex `label` = nyu40 id);
/// when `mesh_path` is given, its vertex count must agree (the `_vh_clean_2.ply` of the scene).
LabelledVertices ReadScanNetLabels(const std::string& labels_ply,
                                   const std::string& mesh_path = "");

/// ScanNet ground truth from the raw annotation: `<scene>_vh_clean_2.ply` (positions), the
/// `.0.010000.segs.json` over-segmentation and `<scene>.aggregation.json` (or
/// `_vh_clean.aggregation.json`) found beside it, raw categories mapped through the TSV column
/// `column` ("id" for ScanNet200, "nyu40id" for NYU40). Unmapped categories give 0; later groups
/// overwrite earlier ones, as in ScanNet's preprocessing.
LabelledVertices ReadScanNetAggregation(const std::string& mesh_path, const std::string& tsv_path,
                                        const std::string& column);

struct MatterportVoteOptions {
    /// When not empty, nyu40 ids outside this list become 0 (unlabeled) before the vote, and ties
    /// go to the earliest of [0, evaluated ids...] (OpenScene's preprocessing). When empty, ties
    /// go to the smallest id.
    std::vector<int> evaluated_ids;
};

/// Matterport3D house/region segmentation mesh: each face's `category_id` is mapped through
/// category_mapping.tsv to nyu40, and each vertex takes the majority label of its faces (vertices
/// without faces get 0).
LabelledVertices ReadMatterportMesh(const std::string& ply_path, const std::string& category_tsv,
                                    const MatterportVoteOptions& options = {});

/// SynthRooms `SCENE/SCENE_gt.ply`: per-vertex `label` = NYU40 id (`instance` is not needed here).
LabelledVertices ReadSynthRoomsGroundTruth(const std::string& gt_ply);

}  // namespace utto::eval::io

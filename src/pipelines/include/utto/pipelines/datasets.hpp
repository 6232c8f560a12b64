#pragma once
// The scenes of a dataset split as `utto run` finds them on disk:
// - scannet: ROOT/scans/<scene>/<scene>_vh_clean_2.ply (+ .labels.ply, .segs.json,
// .aggregation.json,
//   <scene>.sens), split list ROOT/scannetv2_<split>.txt (or ROOT/<split>.txt);
// - matterport: ROOT/<house>/region_segmentations/**/region<k>.ply, one scene per region, houses
// from
//   ROOT/scenes_<split>.txt (or ROOT/<split>.txt);
// - synthrooms: ROOT/<scene>/<scene>_gt.ply (depth/, pose/, intrinsic/ beside it), scenes from
//   ROOT/<split>.txt, else every scene folder under ROOT/<split>/, else under ROOT.
// A --split-file replaces the split list.

#include <string>
#include <vector>

#include "utto/eval/label_set.hpp"
#include "utto/pipelines/evaluate.hpp"

namespace utto::pipelines {

struct DatasetScene {
    std::string id;         ///< unique within the dataset
    std::string reference;  ///< the annotated reference mesh (geometry source)
    std::string depth;      ///< depth data for reconstruction; empty when absent
};

struct DatasetOptions {
    std::string dataset;  ///< synthrooms | scannet | matterport
    std::string root;     ///< dataset root folder
    std::string split = "val";
    std::string split_file;  ///< overrides the split list
    std::string mapping;     ///< scannetv2-labels.combined.tsv or category_mapping.tsv

    /// Throws ConfigError naming the field.
    void Validate() const;
};

/// Scenes of the split in split-list order; throws FileError naming the first missing file.
std::vector<DatasetScene> ListScenes(const DatasetOptions& options);

/// The label sets a dataset is scored on by default (Table 1's columns).
std::vector<std::string> DefaultLabelSets(const std::string& dataset);

/// Where the ground truth of `scene` for `set` is read from and in which format (EvalOptions with
/// gt_format and mapping filled; throws ConfigError when a needed --mapping is missing).
std::pair<std::string, EvalOptions> GroundTruthSource(const DatasetOptions& options,
                                                      const DatasetScene& scene,
                                                      const eval::LabelSet& set, EvalOptions base);

/// Indices of the scenes in shard `index` of `count`: scene k belongs to shard k mod count.
std::vector<size_t> ShardScenes(size_t num_scenes, int index, int count);

}  // namespace utto::pipelines

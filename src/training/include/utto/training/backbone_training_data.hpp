#pragma once
// Training and validation data for the built-in backbone, made in memory from SynthRooms
// (utto_synth): a labelled room is either taken as its mesh vertices or sampled uniformly on its
// surface at 1-2 cm with small noise (a depth-only reconstruction), or only the part of it that one
// scan of the room sees sampled so (a partial map), rotated about Z, scaled
// 0.9-1.1 and shifted, then voxelised and described exactly as at inference.

#include <cstdint>
#include <vector>

#include "utto/core/types.hpp"
#include "utto/models/builtin_backbone.hpp"
#include "utto/synth/room.hpp"

namespace utto::training {

/// A labelled point set: positions, normals and a ScanNet20 class index per point (-1: none).
struct LabelledPoints {
    core::Points3f positions;
    core::Points3f normals;
    std::vector<int> label;  ///< index into ScanNet20 order, -1 outside it
};

/// ScanNet20 class index of every NYU40 id 0..40 (-1 when not in ScanNet20).
std::vector<int> ScanNet20IndexTable();

/// The room of `seed` (drawn by room generator `generator`, synth::RoomOptions) as its mesh
/// vertices (vertex normals, vertex labels).
LabelledPoints RoomVertices(uint64_t seed, int generator = synth::kLatestGenerator);

/// The room of `seed` sampled on its surface at `spacing` metres, with Gaussian noise of
/// `noise` metres along the face normal (deterministic in `rng_seed`).
LabelledPoints RoomSurfaceSamples(uint64_t seed, double spacing, double noise, uint64_t rng_seed,
                                  int generator = synth::kLatestGenerator);

/// The faces of `m` (per-face "label" = NYU40 id) sampled on their surface, as RoomSurfaceSamples.
LabelledPoints MeshSurfaceSamples(const core::Scene& m, double spacing, double noise,
                                  uint64_t rng_seed);

/// The part of the room of `seed` that its default 300-frame scan sees (`utto synth`'s walk;
/// synth::ScannedSurface), sampled as RoomSurfaceSamples: a partial map, as a robot's
/// reconstruction is (no ceiling, walls seen to about 2 m, furniture from one side).
LabelledPoints RoomScanSamples(uint64_t seed, double spacing, double noise, uint64_t rng_seed,
                               int generator = synth::kLatestGenerator);

/// Rotates by `yaw` about Z, scales by `scale` and shifts by `shift`, in place.
void Augment(double yaw, double scale, const Eigen::Vector3d& shift, LabelledPoints* points);

/// Descriptor rows and class indices of up to `max_samples` random labelled points (each row
/// the descriptor of the point's voxel), deterministic in `rng_seed`.
struct TrainingSamples {
    core::MatrixXfR features;
    std::vector<int> label;
};
TrainingSamples DrawSamples(const LabelledPoints& points, const models::DescriptorOptions& options,
                            float voxel_size, int max_samples, uint64_t rng_seed);

/// Per-point argmax over `prototypes` (C x d) of the backbone's embeddings: overall accuracy
/// over labelled points and per-class accuracy (NaN for absent classes).
struct PointAccuracy {
    double accuracy = 0.0;
    int64_t labelled = 0;
    std::vector<double> per_class;
};
PointAccuracy BackboneAccuracy(const models::Backbone& backbone, const LabelledPoints& points,
                               const core::MatrixXfR& prototypes);

/// The mean of `accuracy.per_class` over the classes present (NaN when none is).
double MeanClassAccuracy(const PointAccuracy& accuracy);

/// The ScanNet20 prototypes of the built-in text encoder with CLIP's 7 templates (20 x 256).
core::MatrixXfR BuiltinScanNet20Prototypes();

}  // namespace utto::training

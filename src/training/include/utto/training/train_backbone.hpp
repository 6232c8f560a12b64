#pragma once
// `utto train-backbone`: trains the built-in backbone's MLP on SynthRooms train-split seeds only
// (100000-199999, generated in memory), with a cosine-softmax cross-entropy against the built-in
// text encoder's ScanNet20 prototypes (CLIP's 7 templates). Adam, minibatches, fixed seed.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "utto/synth/room.hpp"

namespace utto::training {

struct TrainBackboneConfig {
    std::string out;               ///< weights file to write
    int scenes = 200;              ///< train scenes, seeds first_seed .. first_seed + scenes - 1
    uint64_t first_seed = 100000;  ///< within the train split, 100000-199999
    uint64_t seed = 1;             ///< initialisation, augmentation and batch order
    int generator = synth::kLatestGenerator;  ///< SynthRooms generator version of the train rooms
    int epochs = 16;                          ///< passes over the samples, >= 1
    int samples_per_scene = 2500;             ///< labelled points drawn per scene
    /// Share of the scenes taken as the part their default scan sees (a partial map, as a robot's
    /// reconstruction is), in [0, 1]; 0: every scene whole.
    double scan_share = 0.0;
    /// The descriptors' normals: "estimated" from the positions alone or "input" (the mesh's).
    std::string normals = "estimated";
    /// Append the object context (patches, objects, distance to walls) to the descriptors.
    bool context = false;
    /// Weight of the alignment term (1 - cos(h, t_y)) added to the cross-entropy: embeddings drawn
    /// towards their class's prototype, so that a scene's class means lie near the prototypes
    /// (what scene-adaptive prototypes average in); 0 = cross-entropy alone.
    double align_weight = 0.0;
    int batch = 256;                    ///< minibatch size
    double learning_rate = 2e-3;        ///< Adam step, cosine-decayed to 5 %
    double logit_scale = 30.0;          ///< cosine-softmax scale (inference uses 100), in (0, 100]
    std::vector<int> hidden{128, 128};  ///< hidden widths
    std::vector<uint64_t> val_seeds{0, 1};  ///< validation seeds scored after training (not used)
    std::string command_line;               ///< recorded in the weights note
    void Validate() const;                  ///< throws ConfigError naming the field and the bound
};

struct TrainBackboneSummary {
    int64_t samples = 0;
    std::vector<double> epoch_loss;      ///< mean weighted loss per epoch
    std::vector<double> epoch_accuracy;  ///< sample accuracy per epoch (train)
    std::vector<double> val_accuracy;    ///< per validation seed, point accuracy on its mesh
    double data_seconds = 0.0;
    double train_seconds = 0.0;
    std::string note;
};

/// Progress of the two long stages, each called with (done, total): scenes generated (from the
/// generating threads, one call at a time), then minibatch steps over all epochs.
struct TrainProgress {
    std::function<void(int64_t, int64_t)> scenes;
    std::function<void(int64_t, int64_t)> steps;
};

/// Trains and writes `config.out` atomically; nothing is written on error. Runs in the caller's
/// task arena (its thread count).
TrainBackboneSummary RunTrainBackbone(const TrainBackboneConfig& config,
                                      const TrainProgress& progress = {});

}  // namespace utto::training

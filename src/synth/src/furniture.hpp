#pragma once
// Private to the room generator: the furniture catalogue (NYU40 id, ScanNet raw category,
// real-world size ranges) and one builder per kind. Builders draw in the object's local frame:
// x across the width, y towards the front, z up, footprint centred on (0, 0), base at z = 0,
// and never leave the box [-w/2, w/2] x [-d/2, d/2] x [0, h].

#include <Eigen/Core>
#include <vector>

#include "utto/synth/mesh_builder.hpp"
#include "utto/synth/random.hpp"

namespace utto::synth::detail {

enum class Kind {
    kChair,
    kOfficeChair,
    kArmchair,
    kTable,
    kRoundTable,
    kCoffeeTable,
    kDesk,
    kBed,
    kSofa,
    kCabinet,
    kFileCabinet,
    kKitchenCabinet,
    kWallCabinet,
    kVanity,
    kBookshelf,
    kPicture,
    kCounterTop,
    kKitchenSink,
    kBathSink,
    kRefrigerator,
    kToilet,
    kBathtub,
    kShowerCurtain,
    kCurtain,
    kWardrobe,
    kTvStand,
    kOttoman,
    kTrashCan,
    kWashingMachine,
    kRadiator
};

struct KindInfo {
    int label;
    const char* category;
    double w0, w1, d0, d1, h0, h1;  ///< size ranges, metres
};

/// Catalogue entry of a kind.
const KindInfo& Info(Kind kind);
/// A size (w, d, h) drawn from the kind's ranges.
Eigen::Vector3d SampleSize(Kind kind, core::Rng& rng);
/// Draws the kind at `size` into `mb` in the builder's current frame (label set by the caller).
/// `shelves`, when given, receives the local heights of the inner boards things can stand on
/// (a bookshelf's bottom and shelves, a tv stand's shelf), lowest first; the draws are the same.
void BuildFurniture(Kind kind, const Eigen::Vector3d& size, core::Rng& rng, MeshBuilder& mb,
                    std::vector<double>* shelves = nullptr);

}  // namespace utto::synth::detail

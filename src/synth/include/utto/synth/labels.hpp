#pragma once
// NYU40 ids used by the synthetic rooms (../shared/data/labels/openscene/nyu40_classes.tsv) and
// the ScanNet20 benchmark subset (../shared/data/labels/scannet/scannet20_classes.tsv).

#include <array>

namespace utto::synth::nyu40 {

inline constexpr int kWall = 1;
inline constexpr int kFloor = 2;
inline constexpr int kCabinet = 3;
inline constexpr int kBed = 4;
inline constexpr int kChair = 5;
inline constexpr int kSofa = 6;
inline constexpr int kTable = 7;
inline constexpr int kDoor = 8;
inline constexpr int kWindow = 9;
inline constexpr int kBookshelf = 10;
inline constexpr int kPicture = 11;
inline constexpr int kCounter = 12;
inline constexpr int kDesk = 14;
inline constexpr int kShelves = 15;
inline constexpr int kCurtain = 16;
inline constexpr int kDresser = 17;
inline constexpr int kMirror = 19;
inline constexpr int kClothes = 21;
inline constexpr int kCeiling = 22;
inline constexpr int kBooks = 23;
inline constexpr int kRefrigerator = 24;
inline constexpr int kTelevision = 25;
inline constexpr int kTowel = 27;
inline constexpr int kShowerCurtain = 28;
inline constexpr int kBox = 29;
inline constexpr int kWhiteboard = 30;
inline constexpr int kNightStand = 32;
inline constexpr int kToilet = 33;
inline constexpr int kSink = 34;
inline constexpr int kLamp = 35;
inline constexpr int kBathtub = 36;
inline constexpr int kBag = 37;
inline constexpr int kOtherFurniture = 39;
inline constexpr int kOtherProp = 40;

/// The 20 NYU40 ids of the ScanNet20 benchmark, in benchmark order.
inline constexpr std::array<int, 20> kScanNet20 = {1,  2,  3,  4,  5,  6,  7,  8,  9,  10,
                                                   11, 12, 14, 16, 24, 28, 33, 34, 36, 39};

/// True when `id` is one of the ScanNet20 ids.
constexpr bool IsScanNet20(int id) {
    for (int v : kScanNet20) {
        if (v == id) return true;
    }
    return false;
}

}  // namespace utto::synth::nyu40

#pragma once
// Label sets for evaluation (docs/method.md §3): the evaluated ids in a fixed order, their names
// and a palette. Ids live in an id space (NYU40 for ScanNet20/40 and Matterport21, ScanNet200's raw
// ids); an id of the space that is not evaluated is "outside the label set", an id beyond the space
// is invalid input.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace utto::eval {

/// Which id space a label set's ids (and its ground truth) live in.
enum class IdSpace { kNyu40, kScanNet200, kCustom };

struct LabelSet {
    std::string name;                            ///< "scannet20", ... or the file it came from
    IdSpace space = IdSpace::kCustom;            ///< where ground-truth ids come from
    int max_id = 0;                              ///< valid ids are 0..max_id (0 = unannotated)
    std::vector<int> ids;                        ///< evaluated ids, in reporting order
    std::vector<std::string> names;              ///< one per id
    std::vector<std::array<uint8_t, 3>> colors;  ///< palette, one per id

    /// Number of evaluated classes C.
    [[nodiscard]] int NumClasses() const { return static_cast<int>(ids.size()); }
    /// Dense table id -> class index (-1 when not evaluated), size max_id + 1.
    [[nodiscard]] std::vector<int> IndexTable() const;
    /// Throws Error when ids are not unique, not within 1..max_id, or the lists differ in length.
    void Validate() const;
};

/// Names of the built-in label sets: scannet20, scannet40, scannet200, matterport21.
std::vector<std::string> BuiltinLabelSetNames();

/// True when `name` is one of BuiltinLabelSetNames().
bool IsBuiltinLabelSet(const std::string& name);

/// A built-in label set; throws ConfigError naming the known sets for an unknown name.
LabelSet BuiltinLabelSet(const std::string& name);

/// The name of an id space as written in metrics files ("nyu40", "scannet200", "custom").
std::string IdSpaceName(IdSpace space);

}  // namespace utto::eval

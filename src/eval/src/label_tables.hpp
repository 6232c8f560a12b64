#pragma once
// Internal: the fixed rows behind the built-in label sets.

#include <cstddef>
#include <cstdint>

namespace utto::eval::tables {

struct LabelRow {
    int id;
    const char* name;
    uint8_t r, g, b;
};

extern const LabelRow kScanNet20[];
extern const size_t kScanNet20Size;
extern const LabelRow kNyu40[];
extern const size_t kNyu40Size;
extern const LabelRow kScanNet200[];
extern const size_t kScanNet200Size;
extern const LabelRow kMatterport21[];
extern const size_t kMatterport21Size;

}  // namespace utto::eval::tables

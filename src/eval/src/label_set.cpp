#include "utto/eval/label_set.hpp"

#include <algorithm>
#include <set>

#include "label_tables.hpp"
#include "utto/core/error.hpp"

namespace utto::eval {
namespace {

// ScanNet v2's raw-category TSV uses ids up to 1357; ScanNet200 evaluates 200 of them.
constexpr int kScanNetRawMaxId = 1357;
constexpr int kNyu40MaxId = 40;

LabelSet FromRows(const std::string& name, IdSpace space, int max_id, const tables::LabelRow* rows,
                  size_t count) {
    LabelSet set;
    set.name = name;
    set.space = space;
    set.max_id = max_id;
    for (size_t i = 0; i < count; ++i) {
        set.ids.push_back(rows[i].id);
        set.names.emplace_back(rows[i].name);
        set.colors.push_back({rows[i].r, rows[i].g, rows[i].b});
    }
    return set;
}

}  // namespace

std::vector<int> LabelSet::IndexTable() const {
    std::vector<int> table(static_cast<size_t>(max_id) + 1, -1);
    for (size_t i = 0; i < ids.size(); ++i)
        table[static_cast<size_t>(ids[i])] = static_cast<int>(i);
    return table;
}

void LabelSet::Validate() const {
    if (ids.empty()) throw core::Error("label set " + name + ": no classes");
    if (names.size() != ids.size() || colors.size() != ids.size()) {
        throw core::Error("label set " + name + ": ids, names and colours differ in length");
    }
    std::set<int> seen;
    for (const int id : ids) {
        if (id < 1 || id > max_id) {
            throw core::Error("label set " + name + ": id " + std::to_string(id) + " outside 1.." +
                              std::to_string(max_id) + " (0 means unannotated)");
        }
        if (!seen.insert(id).second) {
            throw core::Error("label set " + name + ": id " + std::to_string(id) +
                              " appears twice");
        }
    }
}

std::vector<std::string> BuiltinLabelSetNames() {
    return {"scannet20", "scannet40", "scannet200", "matterport21"};
}

bool IsBuiltinLabelSet(const std::string& name) {
    const auto names = BuiltinLabelSetNames();
    return std::find(names.begin(), names.end(), name) != names.end();
}

LabelSet BuiltinLabelSet(const std::string& name) {
    using namespace tables;
    if (name == "scannet20") {
        return FromRows(name, IdSpace::kNyu40, kNyu40MaxId, kScanNet20, kScanNet20Size);
    }
    if (name == "scannet40")
        return FromRows(name, IdSpace::kNyu40, kNyu40MaxId, kNyu40, kNyu40Size);
    if (name == "scannet200") {
        return FromRows(name, IdSpace::kScanNet200, kScanNetRawMaxId, kScanNet200, kScanNet200Size);
    }
    if (name == "matterport21") {
        return FromRows(name, IdSpace::kNyu40, kNyu40MaxId, kMatterport21, kMatterport21Size);
    }
    std::string known;
    for (const auto& n : BuiltinLabelSetNames()) known += (known.empty() ? "" : ", ") + n;
    throw core::ConfigError("--labelset = '" + name + "': unknown label set (built-in: " + known +
                            "; or a path to a label-set file)");
}

std::string IdSpaceName(IdSpace space) {
    switch (space) {
        case IdSpace::kNyu40:
            return "nyu40";
        case IdSpace::kScanNet200:
            return "scannet200";
        case IdSpace::kCustom:
            return "custom";
    }
    return "custom";
}

}  // namespace utto::eval

// Fuzz target: the raw-category mapping tables: eval::io::ReadTsv, ReadScanNetLabelMap (both
// columns), ReadMatterportCategoryMap, and ReadMatterportMesh of a fixed, valid segmentation mesh
// with the input as its category_mapping.tsv.
#include <algorithm>

#include "fuzz_input.hpp"
#include "utto/core/error.hpp"
#include "utto/eval/io/ground_truth.hpp"
#include "utto/eval/io/mappings.hpp"

namespace {

constexpr const char* kMesh =
    "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float "
    "z\n"
    "element face 2\nproperty list uchar int vertex_indices\nproperty int category_id\nend_header\n"
    "0 0 0\n1 0 0\n0 1 0\n1 1 0\n3 0 1 2 1\n3 1 3 2 -1\n";

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string path = utto::fuzz::WriteInput(data, size, "mapping.tsv");
    try {
        const utto::eval::io::TsvTable t = utto::eval::io::ReadTsv(path);
        FUZZ_CHECK(!t.header.empty());
    } catch (const utto::core::Error&) {
    }
    for (const char* column : {"nyu40id", "id"}) {
        try {
            (void)utto::eval::io::ReadScanNetLabelMap(path, column);
        } catch (const utto::core::Error&) {
        }
    }
    std::vector<int> map;
    try {
        map = utto::eval::io::ReadMatterportCategoryMap(path);
        FUZZ_CHECK(!map.empty());
    } catch (const utto::core::Error&) {
    }
    static const std::string mesh = utto::fuzz::WriteInput(kMesh, "region.ply");
    try {
        const utto::eval::io::LabelledVertices v = utto::eval::io::ReadMatterportMesh(mesh, path);
        FUZZ_CHECK(v.labels.size() == 4);
        // Every vertex takes the NYU40 id of one of its faces' categories, or 0.
        for (const int32_t label : v.labels) {
            FUZZ_CHECK(label == 0 || std::find(map.begin(), map.end(), label) != map.end());
        }
    } catch (const utto::core::Error&) {
    }
    return 0;
}

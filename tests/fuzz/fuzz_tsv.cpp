// Fuzz target: the raw-category mapping tables: eval::io::ReadTsv, ReadScanNetLabelMap (both
// columns) and ReadMatterportCategoryMap.
#include "fuzz_input.hpp"
#include "utto/core/error.hpp"
#include "utto/eval/io/mappings.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string path = utto::fuzz::WriteInput(data, size, "mapping.tsv");
    try {
        const utto::eval::io::TsvTable t = utto::eval::io::ReadTsv(path);
        FUZZ_CHECK(!t.header.empty());
    } catch (const utto::Error&) {
    }
    for (const char* column : {"nyu40id", "id"}) {
        try {
            (void)utto::eval::io::ReadScanNetLabelMap(path, column);
        } catch (const utto::Error&) {
        }
    }
    try {
        const std::vector<int> map = utto::eval::io::ReadMatterportCategoryMap(path);
        FUZZ_CHECK(!map.empty());
    } catch (const utto::Error&) {
    }
    return 0;
}

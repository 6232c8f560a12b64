// Fuzz target: eval::io::ReadLabelSetFile (id<TAB>name[<TAB>r g b] rows and directives). An
// accepted set passes its own Validate().
#include "fuzz_input.hpp"
#include "utto/core/error.hpp"
#include "utto/eval/io/label_files.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string path = utto::fuzz::WriteInput(data, size, "labels.tsv");
    try {
        const utto::eval::LabelSet set = utto::eval::io::ReadLabelSetFile(path);
        set.Validate();
        FUZZ_CHECK(static_cast<int>(set.IndexTable().size()) == set.max_id + 1);
    } catch (const utto::core::Error&) {
    }
    return 0;
}

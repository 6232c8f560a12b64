// Fuzz target: eval::io::ReadLabelText (one id per line) and ReadLabels on a .txt file.
#include "fuzz_input.hpp"
#include "utto/core/error.hpp"
#include "utto/eval/io/label_files.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string path = utto::fuzz::WriteInput(data, size, "labels.txt");
    try {
        const std::vector<int32_t> labels = utto::eval::io::ReadLabelText(path);
        FUZZ_CHECK(!labels.empty());
        const utto::eval::io::LabelledVertices v = utto::eval::io::ReadLabels(path);
        FUZZ_CHECK(v.labels == labels && v.text);
        try {
            utto::eval::io::CheckIds(v, utto::eval::io::ResolveLabelSet("scannet20"));
        } catch (const utto::core::Error&) {
        }
    } catch (const utto::core::Error&) {
    }
    return 0;
}

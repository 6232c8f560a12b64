// Fuzz target: the CLIP vocabulary reader (ClipTokenizer's constructor). The input is the file,
// gzipped or not (zlib reads plain files as they are).
#include "fuzz_input.hpp"
#include "utto/core/error.hpp"
#include "utto/models/clip_tokenizer.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string path = utto::fuzz::WriteInput(data, size, "vocab.txt.gz");
    try {
        const utto::models::ClipTokenizer tokenizer(path);
        (void)tokenizer.Encode("a chair");
    } catch (const utto::core::Error&) {
    }
    return 0;
}

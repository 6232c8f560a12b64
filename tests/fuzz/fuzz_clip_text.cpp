// Fuzz target: the CLIP tokenizer on arbitrary text with the real vocabulary
// (clip/bpe_simple_vocab_16e6.txt.gz under $UTTO_DATA_DIR, else ../shared/data beside the source
// tree). Every id is in the vocabulary (special tokens in the text included), and the padded
// tokenization starts with the start token. Without the vocabulary it exits 77 (CTest: skipped), or
// fails when UTTO_REQUIRE_DATA=1.
#include "fuzz_input.hpp"
#include "utto/core/error.hpp"
#include "utto/models/clip_tokenizer.hpp"

namespace {

std::string VocabPath() {
    const char* data = std::getenv("UTTO_DATA_DIR");
    const std::string dir =
        data != nullptr && *data != '\0' ? data : UTTO_SOURCE_DIR "/../shared/data";
    const std::string path = dir + "/clip/bpe_simple_vocab_16e6.txt.gz";
    if (!std::filesystem::exists(path)) {
        const char* required = std::getenv("UTTO_REQUIRE_DATA");
        std::fprintf(stderr, "real data not found: %s (set UTTO_DATA_DIR)\n", path.c_str());
        std::exit(required != nullptr && std::string(required) == "1" ? 1 : 77);
    }
    return path;
}

const utto::models::ClipTokenizer& Tokenizer() {
    static const utto::models::ClipTokenizer tokenizer(VocabPath());
    return tokenizer;
}

}  // namespace

/// Loads the vocabulary before the first input (libFuzzer's 1 s limit applies to inputs only).
extern "C" int LLVMFuzzerInitialize(int* /*argc*/, char*** /*argv*/) {
    (void)Tokenizer();
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    using utto::models::ClipTokenizer;
    const ClipTokenizer& tokenizer = Tokenizer();
    const std::string text(reinterpret_cast<const char*>(data), size);
    try {
        for (const int64_t id : tokenizer.Encode(text))
            FUZZ_CHECK(id >= 0 && id <= ClipTokenizer::kEndToken);
    } catch (const utto::core::Error&) {
    }
    try {
        const std::vector<int64_t> ids =
            tokenizer.Tokenize({text}, ClipTokenizer::kContextLength, true);
        FUZZ_CHECK(ids.size() == ClipTokenizer::kContextLength &&
                   ids[0] == ClipTokenizer::kStartToken);
    } catch (const utto::core::Error&) {
    }
    return 0;
}

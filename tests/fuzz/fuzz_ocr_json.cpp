// Fuzz target: what a cmd: OCR engine writes: io::ReadJson, then ocr::ParseOcrJson. An accepted
// result has four-number boxes and confidences in [0, 1], and survives a round trip through
// OcrResult::ToJson.
#include <nlohmann/json.hpp>

#include "fuzz_input.hpp"
#include "utto/core/error.hpp"
#include "utto/io/provenance.hpp"
#include "utto/ocr/ocr.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string path = utto::fuzz::WriteInput(data, size, "ocr.json");
    try {
        const utto::ocr::OcrResult r = utto::ocr::ParseOcrJson(utto::io::ReadJson(path), "fuzz");
        for (const utto::ocr::TextLine& l : r.lines)
            FUZZ_CHECK(l.confidence >= 0.0 && l.confidence <= 1.0);
        const utto::ocr::OcrResult again = utto::ocr::ParseOcrJson(r.ToJson(), "round trip");
        FUZZ_CHECK(again.lines.size() == r.lines.size());
    } catch (const utto::core::Error&) {
    }
    return 0;
}

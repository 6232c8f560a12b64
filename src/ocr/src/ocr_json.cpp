// The OCR result as JSON, both ways: what `utto ocr` writes and what a cmd: engine must write.
// Apart from the rest of utto_ocr so that the fuzz target compiles it alone.
#include <nlohmann/json.hpp>

#include "utto/core/error.hpp"
#include "utto/ocr/ocr.hpp"

namespace utto::ocr {

nlohmann::json OcrResult::ToJson() const {
    nlohmann::json out = {
        {"engine", engine}, {"version", version}, {"lines", nlohmann::json::array()}};
    for (const TextLine& l : lines)
        out["lines"].push_back({{"text", l.text}, {"box", l.box}, {"confidence", l.confidence}});
    return out;
}

Layout ParseLayout(const std::string& name) {
    if (name == "auto") return Layout::kAuto;
    if (name == "line") return Layout::kLine;
    if (name == "word") return Layout::kWord;
    throw core::ConfigError("layout = '" + name + "': expected auto, line or word");
}

OcrResult ParseOcrJson(const nlohmann::json& doc, const std::string& who) {
    auto fail = [&](const std::string& field, const std::string& expected) {
        throw core::Error(who + " wrote " + field + ": expected " + expected);
    };
    if (!doc.is_object()) fail("its result", "a JSON object");
    OcrResult r;
    r.engine = "cmd";
    if (doc.contains("engine")) {
        if (!doc["engine"].is_string()) fail("\"engine\"", "a string");
        r.engine = doc["engine"].get<std::string>();
    }
    if (doc.contains("version")) {
        if (!doc["version"].is_string()) fail("\"version\"", "a string");
        r.version = doc["version"].get<std::string>();
    }
    if (!doc.contains("lines") || !doc["lines"].is_array()) fail("\"lines\"", "an array");
    for (size_t i = 0; i < doc["lines"].size(); ++i) {
        const nlohmann::json& l = doc["lines"][i];
        const std::string at = "lines[" + std::to_string(i) + "]";
        if (!l.is_object()) fail(at, "an object with text, box and confidence");
        if (!l.contains("text") || !l["text"].is_string()) fail(at + ".text", "a string");
        if (!l.contains("box") || !l["box"].is_array() || l["box"].size() != 4)
            fail(at + ".box", "[x, y, width, height]");
        TextLine line;
        line.text = l["text"].get<std::string>();
        for (size_t k = 0; k < 4; ++k) {
            if (!l["box"][k].is_number_integer()) fail(at + ".box", "four integers");
            line.box[k] = l["box"][k].get<int>();
        }
        if (!l.contains("confidence") || !l["confidence"].is_number())
            fail(at + ".confidence", "a number in [0, 1]");
        line.confidence = l["confidence"].get<double>();
        if (!(line.confidence >= 0.0 && line.confidence <= 1.0))
            fail(at + ".confidence", "a number in [0, 1]");
        r.lines.push_back(std::move(line));
    }
    return r;
}

}  // namespace utto::ocr

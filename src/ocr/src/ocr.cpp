#include "utto/ocr/ocr.hpp"

#include <algorithm>
#include <nlohmann/json.hpp>

#include "tesseract_plugin.hpp"
#include "utto/core/error.hpp"
#include "utto/models/unicode_text.hpp"
#include "utto/plugin/plugin.hpp"

namespace utto::ocr {
namespace {

const detail::TesseractPlugin& Tesseract() {
    static const detail::TesseractPlugin& table = plugin::LoadTable<detail::TesseractPlugin>(
        {"utto_tesseract", "utto_tesseract_plugin_v1",
         "the Tesseract OCR engine (--engine tesseract; Debian: libtesseract5, tesseract-ocr-eng)"},
        detail::kTesseractPluginAbi);
    return table;
}

class TesseractEngine final : public OcrEngine {
  public:
    explicit TesseractEngine(Layout layout) : layout_(layout) {}
    [[nodiscard]] OcrResult Read(const std::string& image_path) const override {
        return Tesseract().read(image_path, static_cast<int>(layout_));
    }

  private:
    Layout layout_;
};

}  // namespace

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

std::unique_ptr<OcrEngine> MakeOcrEngine(const std::string& spec, Layout layout) {
    if (spec == "tesseract") return std::make_unique<TesseractEngine>(layout);
    throw core::ConfigError("engine = '" + spec + "': expected tesseract");
}

OcrResult KeepConfident(OcrResult result, double min_confidence) {
    std::erase_if(result.lines,
                  [&](const TextLine& l) { return !(l.confidence >= min_confidence); });
    return result;
}

std::string NormaliseWhitespace(std::string_view text) {
    std::string out;
    bool space = false;
    for (const char32_t cp : models::DecodeUtf8(std::string(text))) {
        if (models::IsUnicodeSpace(cp)) {
            space = !out.empty();
            continue;
        }
        if (space) out.push_back(' ');
        space = false;
        models::AppendUtf8(cp, &out);
    }
    return out;
}

size_t Levenshtein(std::string_view a, std::string_view b) {
    const std::vector<char32_t> x = models::DecodeUtf8(std::string(a)),
                                y = models::DecodeUtf8(std::string(b));
    std::vector<size_t> row(y.size() + 1);
    for (size_t j = 0; j <= y.size(); ++j) row[j] = j;
    for (size_t i = 1; i <= x.size(); ++i) {
        size_t diagonal = row[0];
        row[0] = i;
        for (size_t j = 1; j <= y.size(); ++j) {
            const size_t up = row[j];
            row[j] =
                std::min({row[j] + 1, row[j - 1] + 1, diagonal + (x[i - 1] == y[j - 1] ? 0 : 1)});
            diagonal = up;
        }
    }
    return row[y.size()];
}

double CharacterSimilarity(std::string_view a, std::string_view b) {
    const double la = static_cast<double>(models::DecodeUtf8(std::string(a)).size()),
                 lb = static_cast<double>(models::DecodeUtf8(std::string(b)).size());
    const double d = static_cast<double>(Levenshtein(a, b));
    if (la + lb + d == 0.0) return 1.0;
    return 1.0 - 2.0 * d / (la + lb + d);
}

}  // namespace utto::ocr

#pragma once
// Optical character recognition behind one interface, for the privacy audit (docs/privacy.md):
// text lines with boxes and confidences from an image file. Specs for MakeOcrEngine:
//   tesseract          Tesseract's LSTM engine (Debian's libtesseract, English), in the plugin
//                      module libutto_tesseract.so, so that commands that never read text never
//                      load it
//   ppocr              PP-OCRv4 (detection, recognition; ONNX Runtime on the CPU) through the
//                      project's Node adapter tools/ppocr/ppocr.mjs (installed by
//                      scripts/install-deps.sh; UTTO_PPOCR_DIR names another folder)
//   cmd:PROG {in} {out}  any external engine: reads the image {in}, writes {out} as JSON
//                      {"engine"?, "version"?, "lines": [{"text", "box": [x, y, w, h],
//                      "confidence" in [0, 1]}]}

#include <array>
#include <memory>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <string_view>
#include <vector>

namespace utto::ocr {

struct TextLine {
    std::string text;          ///< UTF-8, without the trailing newline
    std::array<int, 4> box{};  ///< x, y, width, height in pixels
    double confidence = 0.0;   ///< the engine's, in [0, 1]
};

struct OcrResult {
    std::string engine;           ///< "tesseract"
    std::string version;          ///< the engine's own version string
    std::vector<TextLine> lines;  ///< in reading order
    /// {"engine", "version", "lines": [{"text", "box", "confidence"}]}
    [[nodiscard]] nlohmann::json ToJson() const;
};

/// What the image holds: a page or scene (the engine finds the text), one line, or one word (a
/// crop: Tesseract's page layout analysis finds nothing in most word crops).
enum class Layout { kAuto, kLine, kWord };

/// "auto", "line" or "word"; throws ConfigError otherwise.
Layout ParseLayout(const std::string& name);

struct OcrOptions {
    Layout layout =
        Layout::kAuto;         ///< tesseract: the page segmentation; ppocr: line and word
                               ///< recognise the whole image (no detection); cmd: not passed on
    double timeout_s = 600.0;  ///< cmd: wall-clock limit of one run, > 0
};

class OcrEngine {
  public:
    virtual ~OcrEngine() = default;
    /// Every text line of the image. Throws FileError naming the image when it cannot be read.
    [[nodiscard]] virtual OcrResult Read(const std::string& image_path) const = 0;
    /// Read of every image, in order. Engines that load their models per run (ppocr) read them all
    /// in one run; the others image by image.
    [[nodiscard]] virtual std::vector<OcrResult> ReadMany(
        const std::vector<std::string>& image_paths) const;
};

/// Builds an engine from a spec (see the header comment); throws ConfigError on an unknown spec and
/// FileError when the engine's module is missing.
std::unique_ptr<OcrEngine> MakeOcrEngine(const std::string& spec, const OcrOptions& options = {});

/// The result an external engine wrote (the cmd: contract above); throws Error naming `who` and
/// the field at fault.
OcrResult ParseOcrJson(const nlohmann::json& doc, const std::string& who);

/// The lines at or above `min_confidence`.
OcrResult KeepConfident(OcrResult result, double min_confidence);

/// Runs of Unicode white space collapsed to one space, none at either end.
std::string NormaliseWhitespace(std::string_view text);

/// Levenshtein distance between the Unicode code points of two UTF-8 strings.
size_t Levenshtein(std::string_view a, std::string_view b);

/// Character similarity 1 - d_N in [0, 1], with Yujian and Bo's normalised Levenshtein distance
/// d_N = 2 d / (|a| + |b| + d) (a metric; |.| in code points); 1 for two empty strings.
double CharacterSimilarity(std::string_view a, std::string_view b);

}  // namespace utto::ocr

// utto ocr: the text lines of an image, with boxes and confidences (docs/privacy.md).
#include <spdlog/spdlog.h>

#include <memory>
#include <nlohmann/json.hpp>

#include "command_line.hpp"
#include "commands.hpp"
#include "utto/core/error.hpp"
#include "utto/io/provenance.hpp"
#include "utto/ocr/ocr.hpp"

namespace utto::app {

void RegisterOcr(CLI::App& app, const GlobalOptions& global) {
    struct Options {
        std::string image, engine = "tesseract", layout = "auto", out;
        double min_confidence = 0.95, timeout_s = 600.0;
    };
    auto opt = std::make_shared<Options>();
    auto* cmd = app.add_subcommand("ocr", "Text lines of an image with boxes and confidences");
    cmd->add_option("--image", opt->image, "Image file (PNG, TIFF, JPEG, ...)")->required();
    cmd->add_option("--engine", opt->engine,
                    "tesseract, ppocr or cmd:'PROGRAM {in} {out}' (docs/privacy.md)")
        ->capture_default_str();
    cmd->add_option("--engine-timeout", opt->timeout_s,
                    "cmd: time limit of one run; ppocr: of each image (s)")
        ->capture_default_str();
    cmd->add_option("--layout", opt->layout,
                    "auto (a page or scene) | line | word (the image is one line or one word)")
        ->capture_default_str();
    cmd->add_option("--min-confidence", opt->min_confidence,
                    "Keep lines whose confidence is at least this (0..1)")
        ->capture_default_str();
    cmd->add_option("--out", opt->out, "Output JSON")->required();
    cmd->callback([opt, &global]() {
        if (!(opt->min_confidence >= 0.0 && opt->min_confidence <= 1.0)) {
            throw core::ConfigError("--min-confidence " + std::to_string(opt->min_confidence) +
                                    ": must be in [0, 1]");
        }
        ocr::OcrOptions options;
        options.layout = ocr::ParseLayout(opt->layout);
        options.timeout_s = opt->timeout_s;
        const auto engine = ocr::MakeOcrEngine(opt->engine, options);
        const ocr::OcrResult all = engine->Read(opt->image);
        const ocr::OcrResult kept = ocr::KeepConfident(all, opt->min_confidence);
        nlohmann::json doc = io::RunRecordHeader(CommandLine(), false);
        doc["inputs"] = {{"image", io::DescribeInput(opt->image)}};
        doc["parameters"] = {{"engine", opt->engine},
                             {"layout", opt->layout},
                             {"min_confidence", opt->min_confidence}};
        doc.update(kept.ToJson());
        doc["lines_below_min_confidence"] = all.lines.size() - kept.lines.size();
        io::WriteJson(opt->out, doc);
        if (!global.quiet) {
            spdlog::info("{} {}: {} lines kept of {} (confidence >= {})", kept.engine, kept.version,
                         kept.lines.size(), all.lines.size(), opt->min_confidence);
            spdlog::info("output: {}", opt->out);
        }
    });
}

}  // namespace utto::app

// The Tesseract engine (module libutto_tesseract.so): LSTM only, English; page segmentation by
// Tesseract's automatic mode, or the image taken as one line or one word; one TextLine per text
// line with its mean word confidence.
#include <leptonica/allheaders.h>
#include <tesseract/baseapi.h>

#include <memory>

#include "tesseract_plugin.hpp"
#include "utto/core/error.hpp"

namespace utto::ocr {
namespace {

OcrResult ReadWithTesseract(const std::string& image_path, int layout) {
    setMsgSeverity(L_SEVERITY_NONE);  // Leptonica's messages too: utto reports its own errors
    Pix* pix = pixRead(image_path.c_str());
    if (pix == nullptr)
        throw core::FileError(image_path, "image", "cannot be read as an image (Leptonica)");
    const std::unique_ptr<Pix, void (*)(Pix*)> image(pix, [](Pix* p) { pixDestroy(&p); });
    tesseract::TessBaseAPI api;
    if (api.Init(nullptr, "eng", tesseract::OEM_LSTM_ONLY) != 0) {
        throw core::FileError(image_path, "engine",
                              "Tesseract could not load its English model (install "
                              "tesseract-ocr-eng or set TESSDATA_PREFIX)");
    }
    // Its diagnostics ("Estimating resolution as ...", "Empty page!!") go nowhere: recognition
    // is unchanged, and a command's terminal shows utto's own messages only.
    api.SetVariable("debug_file", "/dev/null");
    api.SetPageSegMode(layout == 1   ? tesseract::PSM_SINGLE_LINE
                       : layout == 2 ? tesseract::PSM_SINGLE_WORD
                                     : tesseract::PSM_AUTO);
    api.SetImage(image.get());
    OcrResult out;
    out.engine = "tesseract";
    out.version = tesseract::TessBaseAPI::Version();
    if (api.Recognize(nullptr) != 0) {
        api.End();
        throw core::FileError(image_path, "image", "Tesseract's recognition failed");
    }
    const std::unique_ptr<tesseract::ResultIterator> it(api.GetIterator());
    if (it != nullptr) {
        do {
            const std::unique_ptr<char[]> text(it->GetUTF8Text(tesseract::RIL_TEXTLINE));
            if (text == nullptr) continue;
            TextLine line;
            line.text = text.get();
            while (!line.text.empty() && (line.text.back() == '\n' || line.text.back() == ' '))
                line.text.pop_back();
            if (line.text.empty()) continue;
            int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
            it->BoundingBox(tesseract::RIL_TEXTLINE, &x0, &y0, &x1, &y1);
            line.box = {x0, y0, x1 - x0, y1 - y0};
            line.confidence = it->Confidence(tesseract::RIL_TEXTLINE) / 100.0;
            out.lines.push_back(std::move(line));
        } while (it->Next(tesseract::RIL_TEXTLINE));
    }
    api.End();
    return out;
}

}  // namespace
}  // namespace utto::ocr

extern "C" __attribute__((visibility("default"))) const utto::ocr::detail::TesseractPlugin*
utto_tesseract_plugin_v1() {
    static const utto::ocr::detail::TesseractPlugin table{utto::ocr::detail::kTesseractPluginAbi,
                                                          utto::ocr::ReadWithTesseract};
    return &table;
}

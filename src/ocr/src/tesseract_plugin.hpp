#pragma once
// Internal: the boundary of libutto_tesseract.so, the plugin module that holds Tesseract and
// Leptonica (tesseract_engine.cpp), loaded on first use by ocr.cpp.

#include <string>

#include "utto/ocr/ocr.hpp"

namespace utto::ocr::detail {

/// Bumped whenever the table or the types that cross it change.
inline constexpr int kTesseractPluginAbi = 1;

/// Layout as it crosses the table: 0 auto, 1 line, 2 word.

struct TesseractPlugin {
    int abi = kTesseractPluginAbi;
    OcrResult (*read)(const std::string& image_path, int layout);
};

}  // namespace utto::ocr::detail

/// The module's one exported symbol.
extern "C" const utto::ocr::detail::TesseractPlugin* utto_tesseract_plugin_v1();

# utto_ocr: text recognition behind one interface (docs/privacy.md). Tesseract and Leptonica are
# confined to the plugin module libutto_tesseract.so, loaded on first use.
pkg_check_modules(TESSERACT REQUIRED IMPORTED_TARGET tesseract lept)

add_library(utto_ocr STATIC src/ocr.cpp src/ocr_json.cpp)
target_include_directories(utto_ocr PUBLIC include)
target_link_libraries(utto_ocr PUBLIC utto_io utto_core nlohmann_json::nlohmann_json PRIVATE utto_models
                      utto_plugin)
utto_configure_target(utto_ocr)
# The ppocr engine's Node adapter and its npm packages (scripts/install-deps.sh: npm ci there).
target_compile_definitions(utto_ocr PRIVATE UTTO_PPOCR_DIR_DEFAULT="${PROJECT_SOURCE_DIR}/tools/ppocr")

# The module compiles what it needs itself (the static libraries are not position-independent);
# core's errors and the result types are headers.
utto_add_plugin(utto_tesseract
                SOURCES src/tesseract_engine.cpp
                LIBS PkgConfig::TESSERACT
                ENTRY utto_tesseract_plugin_v1)
target_include_directories(utto_tesseract PRIVATE include ${PROJECT_SOURCE_DIR}/src/core/include)

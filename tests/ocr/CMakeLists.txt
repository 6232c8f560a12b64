utto_add_test(test_ocr SOURCES test_ocr.cpp LIBS utto_ocr)
target_compile_definitions(test_ocr PRIVATE UTTO_BINARY="$<TARGET_FILE:utto>")
add_dependencies(test_ocr utto utto_plugins)

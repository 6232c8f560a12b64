utto_add_test(test_cli_refine SOURCES test_cli_refine.cpp LIBS utto_io)
target_compile_definitions(test_cli_refine PRIVATE UTTO_BINARY="$<TARGET_FILE:utto>")
add_dependencies(test_cli_refine utto)

utto_add_test(test_cli_refine SOURCES test_cli_refine.cpp LIBS utto_io)
target_compile_definitions(test_cli_refine PRIVATE UTTO_BINARY="$<TARGET_FILE:utto>")
add_dependencies(test_cli_refine utto)

utto_add_test(test_cli_catalogue SOURCES test_cli_catalogue.cpp LIBS utto_io)
target_compile_definitions(test_cli_catalogue PRIVATE UTTO_BINARY="$<TARGET_FILE:utto>")
add_dependencies(test_cli_catalogue utto)

utto_add_test(test_cli_determinism SOURCES test_cli_determinism.cpp LIBS utto_io)
target_compile_definitions(test_cli_determinism PRIVATE UTTO_BINARY="$<TARGET_FILE:utto>")
add_dependencies(test_cli_determinism utto)

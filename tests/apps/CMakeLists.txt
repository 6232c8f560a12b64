utto_add_test(test_cli_refine SOURCES test_cli_refine.cpp LIBS utto_io)
target_compile_definitions(test_cli_refine PRIVATE UTTO_BINARY="$<TARGET_FILE:utto>")
add_dependencies(test_cli_refine utto)

# The README's quick start, end to end with the binary just built (scripts/quickstart.sh).
add_test(NAME QuickStart
         COMMAND ${CMAKE_COMMAND} -E env UTTO=$<TARGET_FILE:utto>
                 ${PROJECT_SOURCE_DIR}/scripts/quickstart.sh ${CMAKE_CURRENT_BINARY_DIR}/quickstart-out)
utto_add_test(test_cli_progress SOURCES test_cli_progress.cpp LIBS utto_io)
target_compile_definitions(test_cli_progress PRIVATE UTTO_BINARY="$<TARGET_FILE:utto>")
add_dependencies(test_cli_progress utto)
utto_add_test(test_progress SOURCES test_progress.cpp ${PROJECT_SOURCE_DIR}/apps/utto/progress.cpp LIBS fmt::fmt)
target_include_directories(test_progress PRIVATE ${PROJECT_SOURCE_DIR}/apps/utto)
# Thread-count determinism of the CLI: synth, reconstruct (with and without fragments), refine,
# segment and eval give the same bytes for --threads 1, 2 and 4 and on a repeated run.
utto_add_test(test_cli_determinism SOURCES test_cli_determinism.cpp LIBS utto_io)
target_compile_definitions(test_cli_determinism PRIVATE UTTO_BINARY="$<TARGET_FILE:utto>")
add_dependencies(test_cli_determinism utto)
# The malformed-input catalogue of the CLI: bad input of every kind, per command, exits 2 naming
# the file and field, and leaves no output (docs/reliability.md).
utto_add_test(test_cli_catalogue SOURCES test_cli_catalogue.cpp LIBS utto_io utto_recon_io)
target_compile_definitions(test_cli_catalogue PRIVATE UTTO_BINARY="$<TARGET_FILE:utto>")
add_dependencies(test_cli_catalogue utto)

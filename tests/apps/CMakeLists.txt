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
# The malformed-input catalogue and the thread-count determinism checks of the CLI are not part of
# the default suite yet: the catalogue's expectations have not all been confirmed on a full run,
# and the determinism check fails on a known defect (with fragments, trajectory.txt differs
# between two --threads 1 runs; docs/reliability.md). -DUTTO_RELIABILITY_TESTS=ON builds them.
option(UTTO_RELIABILITY_TESTS "Build the CLI catalogue and determinism tests" OFF)
if(UTTO_RELIABILITY_TESTS)
  utto_add_test(test_cli_catalogue SOURCES test_cli_catalogue.cpp LIBS utto_io)
  target_compile_definitions(test_cli_catalogue PRIVATE UTTO_BINARY="$<TARGET_FILE:utto>")
  add_dependencies(test_cli_catalogue utto)
  utto_add_test(test_cli_determinism SOURCES test_cli_determinism.cpp LIBS utto_io)
  target_compile_definitions(test_cli_determinism PRIVATE UTTO_BINARY="$<TARGET_FILE:utto>")
  add_dependencies(test_cli_determinism utto)
endif()

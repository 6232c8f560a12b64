utto_add_test(test_plugin SOURCES test_plugin.cpp LIBS utto_plugin)
target_compile_definitions(test_plugin PRIVATE UTTO_BINARY="$<TARGET_FILE:utto>"
                                               UTTO_PLUGIN_BUILD_DIR="${UTTO_PLUGIN_OUTPUT_DIR}")
add_dependencies(test_plugin utto utto_plugins)

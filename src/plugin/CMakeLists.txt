# utto_plugin: finds and loads the shared modules that hold heavy dependencies (LibTorch, Open3D),
# so that a command loads them only when it uses them.
add_library(utto_plugin STATIC src/plugin.cpp)
target_include_directories(utto_plugin PUBLIC include)
target_link_libraries(utto_plugin PUBLIC utto_core PRIVATE ${CMAKE_DL_LIBS})
utto_configure_target(utto_plugin)
target_compile_definitions(utto_plugin PRIVATE UTTO_BUILD_PLUGIN_DIR="${UTTO_PLUGIN_OUTPUT_DIR}")

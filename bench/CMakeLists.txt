# Google Benchmark programs; each writes JSON with the machine described (bench_context.hpp).
function(utto_add_bench name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} benchmark::benchmark TBB::tbb)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/apps/utto)  # heap.hpp
  utto_configure_target(${name})
endfunction()

utto_add_bench(bench_refine SOURCES bench_refine.cpp LIBS utto_core)
utto_add_bench(bench_synth_render SOURCES bench_synth_render.cpp LIBS utto_synth_io utto_synth)
utto_add_bench(bench_eval SOURCES bench_eval.cpp LIBS utto_pipelines)
add_executable(make_planted_scene make_planted_scene.cpp)
target_link_libraries(make_planted_scene PRIVATE utto_io)
utto_configure_target(make_planted_scene)
add_executable(bench_recon bench_recon.cpp)
target_link_libraries(bench_recon PRIVATE utto_pipelines utto_recon_io utto_recon benchmark::benchmark TBB::tbb nlohmann_json::nlohmann_json)
target_compile_definitions(bench_recon PRIVATE UTTO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
utto_configure_target(bench_recon)
utto_add_bench(bench_phi SOURCES bench_phi.cpp LIBS utto_pipelines)
utto_add_bench(bench_builtin_backbone SOURCES bench_builtin_backbone.cpp LIBS utto_training)
utto_add_bench(bench_segment SOURCES bench_segment.cpp LIBS utto_pipelines utto_synth)
utto_add_bench(bench_fuse2d SOURCES bench_fuse2d.cpp LIBS utto_pipelines utto_render)
# Tracking diagnosis harness (not a benchmark, not shipped): ICP against a TSDF fused at the true
# poses and against the exact mesh, frame by frame (docs/reconstruction.md).
add_executable(diag_tracking diag_tracking.cpp)
target_link_libraries(diag_tracking PRIVATE utto_recon utto_synth TBB::tbb)
utto_configure_target(diag_tracking)

add_executable(diag_coverage diag_coverage.cpp)
target_link_libraries(diag_coverage PRIVATE utto_synth utto_io TBB::tbb)
utto_configure_target(diag_coverage)

# View diagnosis (not a benchmark, not shipped): the planner's private observability per frame.
add_executable(diag_views diag_views.cpp)
target_include_directories(diag_views PRIVATE ${PROJECT_SOURCE_DIR}/src/synth/src)
target_link_libraries(diag_views PRIVATE utto_synth TBB::tbb)
utto_configure_target(diag_views)

# Backbone validation on whole rooms and on one scan's part (not a benchmark).
add_executable(diag_backbone diag_backbone.cpp)
target_link_libraries(diag_backbone PRIVATE utto_training)
utto_configure_target(diag_backbone)

# Scene-adaptive prototypes with the built-in models against oracle evidence (not a benchmark).
add_executable(diag_prototypes diag_prototypes.cpp)
target_link_libraries(diag_prototypes PRIVATE utto_training utto_eval)
utto_configure_target(diag_prototypes)
utto_add_bench(bench_ground SOURCES bench_ground.cpp LIBS utto_pipelines utto_synth)

# A segmented run folder of N vertices for bench/view_page.sh (the `utto view` page's size and
# first-frame time in headless Chromium).
add_executable(make_view_scene make_view_scene.cpp)
target_link_libraries(make_view_scene PRIVATE utto_eval utto_io)
utto_configure_target(make_view_scene)

# Whole commands as processes: start-up (--version, --help) and the end-to-end runs.
utto_add_bench(bench_commands SOURCES bench_commands.cpp LIBS utto_io utto_synth)
target_compile_definitions(bench_commands PRIVATE UTTO_BINARY="$<TARGET_FILE:utto>")
add_dependencies(bench_commands utto)
add_executable(diag_context diag_context.cpp)
target_link_libraries(diag_context PRIVATE utto_models)
utto_configure_target(diag_context)

# Google Benchmark programs; each writes JSON with the machine described (bench_context.hpp).
function(utto_add_bench name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} benchmark::benchmark TBB::tbb)
  utto_configure_target(${name})
endfunction()

utto_add_bench(bench_refine SOURCES bench_refine.cpp LIBS utto_core)
utto_add_bench(bench_synth_render SOURCES bench_synth_render.cpp LIBS utto_synth_io utto_synth)
utto_add_bench(bench_eval SOURCES bench_eval.cpp LIBS utto_pipelines)
utto_add_bench(bench_builtin_backbone SOURCES bench_builtin_backbone.cpp LIBS utto_pipelines)

add_executable(bench_eval bench_eval.cpp)
target_link_libraries(bench_eval PRIVATE utto_pipelines benchmark::benchmark)
utto_configure_target(bench_eval)

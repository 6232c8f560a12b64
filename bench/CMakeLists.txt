
add_executable(bench_recon bench_recon.cpp)
target_link_libraries(bench_recon PRIVATE utto_recon_io utto_recon benchmark::benchmark TBB::tbb)
target_compile_definitions(bench_recon PRIVATE UTTO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
utto_configure_target(bench_recon)

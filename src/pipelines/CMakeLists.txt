# utto_pipelines: each pipeline composes the core and io from one config struct.
add_library(utto_pipelines STATIC
  src/eval_recon.cpp
  src/reconstruct.cpp
  src/threading.cpp
)
target_include_directories(utto_pipelines PUBLIC include)
target_link_libraries(utto_pipelines PUBLIC utto_recon_io utto_recon utto_io utto_core TBB::tbb PRIVATE spdlog::spdlog fmt::fmt)
utto_configure_target(utto_pipelines)

find_package(PNG REQUIRED)
# utto_pipelines: each pipeline composes the core and io from one config struct.
add_library(utto_pipelines STATIC
  src/encode_text.cpp
  src/refine.cpp
  src/refine_outputs.cpp
  src/synth.cpp
  src/datasets.cpp
  src/evaluate.cpp
  src/methods.cpp
  src/metrics_json.cpp
  src/phi.cpp
  src/phi_run.cpp
  src/results_index.cpp
  src/run_split.cpp
  src/fuse2d.cpp
  src/segment.cpp
  src/segment_classes.cpp
  src/segment_phi.cpp
  src/split_results.cpp
  src/table.cpp
  src/eval_recon.cpp
  src/reconstruct.cpp
  src/threading.cpp
  src/tta_plan.cpp
  src/ground.cpp
  src/eval_ground.cpp
  src/plan_file.cpp
  src/privacy.cpp
)
target_include_directories(utto_pipelines PUBLIC include)
target_link_libraries(utto_pipelines PUBLIC utto_models utto_synth_io utto_synth utto_eval_io utto_eval utto_recon_io
                      utto_recon utto_ground utto_render utto_io utto_core TBB::tbb PRIVATE spdlog::spdlog fmt::fmt PNG::PNG
                      utto_ocr utto_opencv)
utto_configure_target(utto_pipelines)

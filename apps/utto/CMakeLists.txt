# The utto command-line tool: main.cpp plus one cmd_<name>.cpp per subcommand.
add_executable(utto
  cmd_eval.cpp
  cmd_run.cpp
  cmd_table.cpp
  main.cpp
  interrupt.cpp
  cmd_refine.cpp
  cmd_tta_plan.cpp
  cmd_encode_text.cpp
  cmd_synth.cpp
  cmd_eval_recon.cpp
  cmd_reconstruct.cpp
  cmd_phi.cpp
  cmd_segment.cpp
  cmd_fuse2d.cpp
  cmd_train_backbone.cpp
  cmd_ground.cpp
  cmd_eval_ground.cpp
  cmd_view.cpp
  cmd_ocr.cpp
  cmd_privacy.cpp
  progress.cpp
)
target_include_directories(utto SYSTEM PRIVATE ${CLI11_INCLUDE_DIR})
target_link_libraries(utto PRIVATE utto_view utto_pipelines utto_training utto_ocr spdlog::spdlog
                      fmt::fmt)
utto_configure_target(utto)
# The plugin modules (LibTorch, Open3D) are built with the tool, next to it.
add_dependencies(utto utto_plugins)

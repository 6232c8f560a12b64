# utto_training: the built-in backbone's training loop and its SynthRooms training data (made in
# memory). Writes only the weights file, through utto_models.
add_library(utto_training STATIC
  src/backbone_training_data.cpp
  src/train_backbone.cpp
)
target_include_directories(utto_training PUBLIC include)
target_link_libraries(utto_training PUBLIC utto_models utto_synth utto_core PRIVATE utto_eval TBB::tbb)
utto_configure_target(utto_training)

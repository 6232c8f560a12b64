# utto_models: frozen-model interfaces (text encoders, backbones, image encoders) and adapters.
# LibTorch is confined to src/torch_models.cpp (its headers cost ~13 s per translation unit).
find_package(Torch REQUIRED)

add_library(utto_models STATIC
  src/unicode_text.cpp
  src/clip_tokenizer.cpp
  src/prompt_templates.cpp
  src/text_encoder.cpp
  src/wordnet.cpp
  src/wordnet_text_encoder.cpp
  src/table_text_encoder.cpp
  src/subprocess.cpp
  src/backbone.cpp
  src/voxel_grid.cpp
  src/geometric_descriptors.cpp
  src/mlp.cpp
  src/builtin_backbone.cpp
  src/command_backbone.cpp
  src/colormap.cpp
  src/builtin_image_encoder.cpp
  src/model_factories.cpp
  src/torch_models.cpp
)
target_include_directories(utto_models PUBLIC include)
target_link_libraries(utto_models PUBLIC utto_io utto_core PRIVATE ZLIB::ZLIB TBB::tbb ${TORCH_LIBRARIES})
target_include_directories(utto_models SYSTEM PRIVATE ${TORCH_INCLUDE_DIRS})
utto_configure_target(utto_models)
target_compile_definitions(utto_models PRIVATE UTTO_DATA_DIR_BUILTIN="${CMAKE_CURRENT_SOURCE_DIR}/data")

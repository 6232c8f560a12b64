# utto_models: frozen-model interfaces (text encoders, backbones, image encoders) and adapters.
# LibTorch is confined to src/torch_models.cpp (its headers cost ~13 s per translation unit), built
# as the plugin module libutto_torch.so and loaded on first use (src/torch_loader.cpp).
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
  src/model_checks.cpp
  src/voxel_grid.cpp
  src/geometric_descriptors.cpp
  src/context_features.cpp
  src/mlp.cpp
  src/builtin_backbone.cpp
  src/command_backbone.cpp
  src/colormap.cpp
  src/builtin_image_encoder.cpp
  src/model_factories.cpp
  src/torch_loader.cpp
)
target_include_directories(utto_models PUBLIC include)
target_link_libraries(utto_models PUBLIC utto_io utto_core PRIVATE utto_plugin ZLIB::ZLIB TBB::tbb)
utto_configure_target(utto_models)
target_compile_definitions(utto_models PRIVATE UTTO_DATA_DIR_BUILTIN="${CMAKE_CURRENT_SOURCE_DIR}/data")

# The module compiles what it needs of utto_models itself (position-independent, unlike the static
# libraries): the adapters, the CLIP tokenizer and the shared checks; the interfaces and core's errors are headers.
utto_add_plugin(utto_torch
                SOURCES src/torch_models.cpp src/clip_tokenizer.cpp src/unicode_text.cpp
                        src/model_checks.cpp
                LIBS Eigen3::Eigen ZLIB::ZLIB ${TORCH_LIBRARIES}
                ENTRY utto_torch_plugin_v1)
target_include_directories(utto_torch PRIVATE include ${PROJECT_SOURCE_DIR}/src/core/include
                                              ${PROJECT_SOURCE_DIR}/src/io/include)
target_include_directories(utto_torch SYSTEM PRIVATE ${TORCH_INCLUDE_DIRS})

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
)
target_include_directories(utto_models PUBLIC include)
target_link_libraries(utto_models PUBLIC utto_io utto_core PRIVATE ZLIB::ZLIB TBB::tbb)
utto_configure_target(utto_models)

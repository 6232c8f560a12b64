#pragma once
// Internal: the boundary of libutto_torch.so, the plugin module that holds the TorchScript and CLIP
// adapters and with them all of LibTorch (torch_models.cpp). The rest of utto reaches it only
// through this table, loaded on first use (torch_loader.cpp), so commands that never run a
// TorchScript model never load LibTorch.

#include <memory>
#include <string>

#include "utto/models/backbone.hpp"
#include "utto/models/image_encoder.hpp"
#include "utto/models/text_encoder.hpp"

namespace utto::models::detail {

/// Bumped whenever the table or the classes that cross it change.
inline constexpr int kTorchPluginAbi = 1;

struct TorchPlugin {
    int abi = kTorchPluginAbi;
    std::unique_ptr<Backbone> (*make_backbone)(const std::string& model_path, int threads);
    std::unique_ptr<TextEncoder> (*make_clip_text_encoder)(const std::string& model_path,
                                                           const std::string& vocab_path,
                                                           int threads);
    std::unique_ptr<ImageEncoder> (*make_image_encoder)(const std::string& model_path, int threads);
};

}  // namespace utto::models::detail

/// The module's one exported symbol.
extern "C" const utto::models::detail::TorchPlugin* utto_torch_plugin_v1();

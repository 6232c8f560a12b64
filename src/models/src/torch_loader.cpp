// The host side of the TorchScript adapters: loads libutto_torch.so on first use.
#include "torch_plugin.hpp"
#include "utto/models/torch_models.hpp"
#include "utto/plugin/plugin.hpp"

namespace utto::models {
namespace {

const detail::TorchPlugin& Plugin() {
    static const detail::TorchPlugin& table = plugin::LoadTable<detail::TorchPlugin>(
        {"utto_torch", "utto_torch_plugin_v1",
         "the TorchScript and CLIP adapters (torchscript:, clip:)"},
        detail::kTorchPluginAbi);
    return table;
}

}  // namespace

std::unique_ptr<Backbone> MakeTorchScriptBackbone(const std::string& model_path, int threads) {
    return Plugin().make_backbone(model_path, threads);
}

std::unique_ptr<TextEncoder> MakeClipTextEncoder(const std::string& model_path,
                                                 const std::string& vocab_path, int threads) {
    return Plugin().make_clip_text_encoder(model_path, vocab_path, threads);
}

std::unique_ptr<ImageEncoder> MakeTorchScriptImageEncoder(const std::string& model_path,
                                                          int threads) {
    return Plugin().make_image_encoder(model_path, threads);
}

}  // namespace utto::models

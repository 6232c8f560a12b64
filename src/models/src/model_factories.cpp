// The spec-string factories of the text and image encoders (backbone.cpp has the backbone's).
#include <filesystem>

#include "utto/core/error.hpp"
#include "utto/models/builtin_image_encoder.hpp"
#include "utto/models/image_encoder.hpp"
#include "utto/models/table_text_encoder.hpp"
#include "utto/models/text_encoder.hpp"
#include "utto/models/torch_models.hpp"
#include "utto/models/wordnet_text_encoder.hpp"

namespace utto::models {
namespace {

struct Spec {
    std::string scheme;
    std::string first;   ///< the path
    std::string second;  ///< after a comma: vocabulary or names file
};

Spec ParseSpec(const std::string& spec) {
    Spec s;
    const size_t colon = spec.find(':');
    s.scheme = spec.substr(0, colon);
    if (colon == std::string::npos) return s;
    const std::string rest = spec.substr(colon + 1);
    const size_t comma = rest.rfind(',');
    s.first = rest.substr(0, comma);
    if (comma != std::string::npos) s.second = rest.substr(comma + 1);
    return s;
}

}  // namespace

std::unique_ptr<TextEncoder> MakeTextEncoder(const std::string& spec,
                                             const TextEncoderOptions& options) {
    const Spec s = ParseSpec(spec);
    if (s.scheme == "builtin" && s.first.empty()) {
        WordNetEncoderConfig config;
        config.wordnet_dir = options.wordnet_dir;
        return std::make_unique<WordNetTextEncoder>(config);
    }
    if (s.scheme == "table" && !s.first.empty())
        return std::make_unique<TableTextEncoder>(s.first, s.second);
    if (s.scheme == "clip" && !s.first.empty()) {
        if (!std::filesystem::exists(s.first))
            throw core::FileError(s.first, "CLIP model", "not found");
        std::string vocab = !s.second.empty() ? s.second : options.clip_vocab;
        if (vocab.empty())
            vocab = (std::filesystem::path(s.first).parent_path() / "bpe_simple_vocab_16e6.txt.gz")
                        .string();
        if (!std::filesystem::exists(vocab)) {
            throw core::FileError(vocab, "CLIP vocabulary",
                                  "not found; give it as clip:MODEL.pt,VOCAB.txt.gz");
        }
        return MakeClipTextEncoder(s.first, vocab, options.threads);
    }
    throw core::ConfigError(
        "text encoder = '" + spec +
        "': expected builtin, clip:MODEL.pt[,VOCAB.txt.gz] or table:T.npy[,NAMES.txt]");
}

std::unique_ptr<ImageEncoder> MakeImageEncoder(const std::string& spec,
                                               const ImageEncoderOptions& options) {
    const Spec s = ParseSpec(spec);
    if (s.scheme == "torchscript" && !s.first.empty() && s.second.empty())
        return MakeTorchScriptImageEncoder(s.first, options.threads);
    if (s.scheme == "builtin" && s.first.empty()) return std::make_unique<BuiltinImageEncoder>();
    throw core::ConfigError("image encoder = '" + spec +
                            "': expected builtin or torchscript:MODEL.pt");
}

}  // namespace utto::models

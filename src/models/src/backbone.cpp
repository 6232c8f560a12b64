#include "utto/models/backbone.hpp"

#include "utto/core/error.hpp"
#include "utto/models/builtin_backbone.hpp"
#include "utto/models/command_backbone.hpp"
#include "utto/models/torch_models.hpp"

namespace utto::models {

void BackboneOptions::Validate() const {
    if (!(timeout_s > 0.0))
        throw core::ConfigError("backbone timeout_s = " + std::to_string(timeout_s) +
                                ": must be > 0");
    if (threads < 0)
        throw core::ConfigError("threads = " + std::to_string(threads) + ": must be >= 0");
}

std::unique_ptr<Backbone> MakeBackbone(const std::string& spec, const BackboneOptions& options) {
    options.Validate();
    const size_t colon = spec.find(':');
    const std::string scheme = spec.substr(0, colon);
    std::string arg = colon == std::string::npos ? "" : spec.substr(colon + 1);
    if (arg.size() >= 2 && (arg.front() == '\'' || arg.front() == '"') &&
        arg.back() == arg.front()) {
        arg = arg.substr(1, arg.size() - 2);
    }
    if (scheme == "torchscript" && !arg.empty())
        return MakeTorchScriptBackbone(arg, options.threads);
    if (scheme == "cmd" && !arg.empty())
        return std::make_unique<CommandBackbone>(arg, options.timeout_s);
    if (scheme == "builtin") {
        const std::string path = arg.empty() ? DefaultBuiltinBackboneWeights() : arg;
        return std::make_unique<BuiltinBackbone>(BuiltinBackbone::Load(path));
    }
    throw core::ConfigError(
        "backbone = '" + spec +
        "': expected builtin[:WEIGHTS.bin], torchscript:MODEL.pt or cmd:'PROGRAM {in} {out}'");
}

}  // namespace utto::models

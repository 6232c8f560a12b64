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

void ValidateGeometry(const core::Points3f& positions, const core::Points3f& normals,
                      const std::string& who) {
    if (positions.rows() == 0) throw core::Error(who + ": the scene has no vertices");
    if (normals.rows() != positions.rows()) {
        throw core::Error(who + ": " + std::to_string(positions.rows()) + " positions but " +
                          std::to_string(normals.rows()) + " normals (estimate normals first)");
    }
    if (!positions.allFinite() || !normals.allFinite())
        throw core::Error(who + ": non-finite positions or normals");
}

void ValidateEmbeddings(const core::MatrixXfR& embeddings, int64_t rows, const std::string& who) {
    if (embeddings.rows() != rows) {
        throw core::Error(who + " returned " + std::to_string(embeddings.rows()) + " rows for " +
                          std::to_string(rows) +
                          " vertices (expected one embedding per vertex, V x d)");
    }
    if (embeddings.cols() < 1) throw core::Error(who + " returned embeddings of dimension 0");
    for (Eigen::Index r = 0; r < embeddings.rows(); ++r) {
        if (!embeddings.row(r).allFinite()) {
            throw core::Error(who + " returned a non-finite value (NaN or inf) in row " +
                              std::to_string(r));
        }
    }
}

}  // namespace utto::models

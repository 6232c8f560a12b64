#pragma once
// Text encoders map class names, each in several prompt templates, to unit embeddings in the
// backbone's text space (docs/method.md §2.2, §2.4). Specs for MakeTextEncoder:
//   builtin                      the WordNet lexical encoder (wordnet_text_encoder.hpp)
//   clip:MODEL.pt[,VOCAB.txt.gz] a CLIP TorchScript checkpoint + CLIP's BPE vocabulary
//   table:T.npy[,NAMES.txt]      precomputed embeddings (table_text_encoder.hpp)

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "utto/core/types.hpp"

namespace utto::models {

/// C x K x d embeddings: row c * K + k of `rows` is class c in template k, L2-normalised.
struct TextEmbeddings {
    int64_t num_classes = 0;
    int64_t num_templates = 0;
    core::MatrixXfR rows;  ///< (C * K) x d
    std::vector<std::string>
        notes;  ///< remarks on how names were resolved (fallbacks, ignored input)

    [[nodiscard]] int64_t Dim() const { return rows.cols(); }
    /// Row index of class c in template k.
    [[nodiscard]] int64_t Index(int64_t c, int64_t k) const { return c * num_templates + k; }
    /// C x d prototypes t_c = norm(mean_k rows(c, k)) (docs/method.md §2.2).
    [[nodiscard]] core::MatrixXfR Prototypes() const;
};

class TextEncoder {
  public:
    virtual ~TextEncoder() = default;
    /// Encodes every class name in every template ("{}" marks where the name goes).
    [[nodiscard]] virtual TextEmbeddings Encode(
        const std::vector<std::string>& class_names,
        const std::vector<std::string>& templates) const = 0;
    /// A short description for run records ("builtin wordnet 256-d", "clip:/path.pt").
    [[nodiscard]] virtual std::string Describe() const = 0;
};

struct TextEncoderOptions {
    std::string
        clip_vocab;  ///< CLIP vocabulary (.txt.gz); default: beside the model, if not in the spec
    std::string wordnet_dir;  ///< WordNet database folder; empty = WordNet::DefaultDir()
    int threads = 0;          ///< LibTorch intra-op threads; 0 = all cores
};

/// Builds a text encoder from a spec (see the header comment); throws ConfigError on a bad spec.
std::unique_ptr<TextEncoder> MakeTextEncoder(const std::string& spec,
                                             const TextEncoderOptions& options = {});

/// Substitutes `name` for the single "{}" of `templ`; throws ConfigError unless there is exactly
/// one.
std::string FillTemplate(const std::string& templ, const std::string& name);

/// Checks every template has exactly one "{}"; throws ConfigError naming the first bad one.
void ValidateTemplates(const std::vector<std::string>& templates);

/// L2-normalises each row in place (zero rows stay zero).
void NormalizeRows(core::MatrixXfR* m);

}  // namespace utto::models

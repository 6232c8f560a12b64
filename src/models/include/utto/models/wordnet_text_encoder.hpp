#pragma once
// The built-in text encoder ("builtin"): a deterministic lexical embedding on WordNet 3.0 nouns,
// an honest offline stand-in for CLIP's text tower. d = content_dim + style_dim (224 + 32).
//
// Content (first content_dim dims). Every noun synset a has a fixed pseudo-random Gaussian vector
// r(a) seeded by its offset. A synset s embeds as E(s) = norm( sum over its hypernym closure
// (@ and @i pointers) of decay^dist(s, a) r(a) ), so synsets sharing near ancestors are close and
// members of one synset are identical (couch = sofa). A lemma embeds as the normalised mix of its
// senses' E weighted by tagged frequency (cntlist) times `physical_prior` for senses under
// physical_entity (an indoor-scene prior: "table" is the furniture, not the tabular array); with
// no tagged sense, its first physical sense (else its first sense) is used.
// Name resolution: lower case, '_' / '-' / spaces unified; the whole name as a collocation
// ("shower curtain" -> shower_curtain), then with '-' and concatenated, each through morphy
// (plurals, noun.exc) -- unless the collocation has no physical sense while its head noun has one
// ("kitchen cabinet" the advisers vs "cabinet" the furniture); else the longest suffix
// collocation is the head, plus modifier_weight times each modifier found (in "X of Y" the head
// is in X); a single unknown word is split into a known head suffix (and modifier); else a vector
// hashed from the name. Each fallback adds a note to TextEmbeddings::notes.
//
// Style (last style_dim dims). The template text outside "{}" adds a hashed vector of norm
// style_norm there and nothing to the content, so every template adds a same-norm vector
// orthogonal to the content space: a template cannot change which class a content-space feature
// is closest to. Rows are normalised to unit length.

#include <Eigen/Core>
#include <memory>
#include <string>

#include "utto/models/text_encoder.hpp"
#include "utto/models/wordnet.hpp"

namespace utto::models {

struct WordNetEncoderConfig {
    std::string wordnet_dir;        ///< empty = WordNet::DefaultDir()
    int content_dim = 224;          ///< >= 8
    int style_dim = 32;             ///< >= 1
    double hypernym_decay = 0.7;    ///< weight of an ancestor at distance n is decay^n, in (0, 1)
    double physical_prior = 8.0;    ///< sense-weight factor for physical senses, >= 1
    double modifier_weight = 0.25;  ///< weight of modifiers of a head noun, in [0, 1]
    double style_norm = 0.5;        ///< norm of the template vector before row normalisation, >= 0
    uint64_t seed = 0x75747430ULL;  ///< seeds r(a) and the hashed vectors
    void Validate() const;          ///< throws ConfigError naming the field and the bound
};

/// How one class name was resolved to WordNet.
struct ResolvedName {
    Eigen::VectorXf content;  ///< unit norm, content_dim
    std::string lemma;        ///< the WordNet lemma used as head ("" when hashed)
    std::string note;         ///< empty when the whole name was found
};

class WordNetTextEncoder : public TextEncoder {
  public:
    explicit WordNetTextEncoder(const WordNetEncoderConfig& config = {});
    [[nodiscard]] TextEmbeddings Encode(const std::vector<std::string>& class_names,
                                        const std::vector<std::string>& templates) const override;
    [[nodiscard]] std::string Describe() const override;

    /// The content embedding of one name and how it was found.
    [[nodiscard]] ResolvedName Resolve(const std::string& name) const;
    /// E(s) of a synset (unit norm, content_dim).
    [[nodiscard]] Eigen::VectorXf SynsetEmbedding(uint32_t offset) const;
    /// Lemma embedding (sense mix), or an empty vector when `lemma` is not a WordNet noun.
    [[nodiscard]] Eigen::VectorXf LemmaEmbedding(const std::string& lemma) const;
    /// The style vector of a template (norm style_norm, style_dim).
    [[nodiscard]] Eigen::VectorXf StyleVector(const std::string& templ) const;

    [[nodiscard]] const WordNet& wordnet() const { return *wordnet_; }
    [[nodiscard]] const WordNetEncoderConfig& config() const { return config_; }

  private:
    [[nodiscard]] std::string FindLemma(const std::vector<std::string>& words) const;
    [[nodiscard]] bool IsPhysical(uint32_t offset) const;
    [[nodiscard]] bool HasPhysicalSense(const std::string& lemma) const;
    [[nodiscard]] bool HasPhysicalHead(const std::vector<std::string>& words) const;

    WordNetEncoderConfig config_;
    std::shared_ptr<const WordNet> wordnet_;
};

}  // namespace utto::models

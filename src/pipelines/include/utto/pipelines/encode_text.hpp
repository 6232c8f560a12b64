#pragma once
// `utto encode-text`: class names x prompt templates through a text encoder into a C x K x d
// float32 .npy (row-normalised), with a run record beside it (OUT.json).

#include <string>
#include <vector>

namespace utto::pipelines {

struct EncodeTextConfig {
    std::string classes;  ///< a class-list file, or names separated by commas
    std::string text_encoder =
        "builtin";                     ///< builtin | clip:MODEL.pt[,VOCAB] | table:T.npy[,NAMES]
    std::string templates = "clip80";  ///< single | clip7 | clip80 | bare | a template file
    std::string clip_vocab;            ///< CLIP vocabulary when not given in the spec
    std::string wordnet_dir;   ///< WordNet folder; empty = $WNSEARCHDIR or /usr/share/wordnet
    std::string out;           ///< the .npy to write
    int threads = 0;           ///< 0 = all cores
    std::string command_line;  ///< recorded in the run record
    void Validate() const;     ///< throws ConfigError naming the field
};

struct EncodeTextSummary {
    std::vector<std::string> class_names;
    int64_t num_templates = 0;
    int64_t dim = 0;
    std::vector<std::string> notes;  ///< how names were resolved (fallbacks)
    double seconds = 0.0;
    std::string record_path;
    /// One line: "20 classes x 80 templates x 256 dims in 0.41 s -> OUT".
    [[nodiscard]] std::string BriefReport(const std::string& out) const;
};

/// Parses --classes: an existing file is read as a class list, anything else is split at commas.
std::vector<std::string> ParseClassNames(const std::string& classes);

/// Encodes and writes `config.out` and `config.out + ".json"`; nothing is written on error.
EncodeTextSummary RunEncodeText(const EncodeTextConfig& config);

}  // namespace utto::pipelines

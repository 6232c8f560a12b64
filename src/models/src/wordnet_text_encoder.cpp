#include "utto/models/wordnet_text_encoder.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <sstream>

#include "utto/core/error.hpp"
#include "utto/core/random.hpp"

namespace utto::models {
namespace {

constexpr uint32_t kPhysicalEntity = 1930;  // synset 00001930 physical_entity

std::vector<std::string> NormalizedWords(const std::string& name) {
    std::string s;
    for (unsigned char c : name) {
        s.push_back((c == '_' || c == '-' || std::isspace(c) != 0)
                        ? ' '
                        : static_cast<char>(std::tolower(c)));
    }
    std::istringstream in(s);
    std::vector<std::string> words;
    std::string w;
    while (in >> w) words.push_back(w);
    return words;
}

std::string Join(const std::vector<std::string>& words, size_t begin, size_t end, const char* sep) {
    std::string out;
    for (size_t k = begin; k < end; ++k) out += (k > begin ? sep : "") + words[k];
    return out;
}

Eigen::VectorXf GaussianVector(uint64_t seed, int dim) {
    core::Rng rng(seed);
    Eigen::VectorXf v(dim);
    for (int k = 0; k < dim; ++k) v[k] = static_cast<float>(rng.NormalFromOpenUnits());
    return v;
}

Eigen::VectorXf Normalized(Eigen::VectorXf v) {
    const float n = v.norm();
    if (n > 0.0f) v /= n;
    return v;
}

}  // namespace

void WordNetEncoderConfig::Validate() const {
    auto fail = [](const std::string& what) {
        throw core::ConfigError("builtin text encoder: " + what);
    };
    if (content_dim < 8) fail("content_dim = " + std::to_string(content_dim) + ": must be >= 8");
    if (style_dim < 1) fail("style_dim = " + std::to_string(style_dim) + ": must be >= 1");
    if (!(hypernym_decay > 0.0 && hypernym_decay < 1.0))
        fail("hypernym_decay = " + std::to_string(hypernym_decay) + ": must be in (0, 1)");
    if (!(physical_prior >= 1.0))
        fail("physical_prior = " + std::to_string(physical_prior) + ": must be >= 1");
    if (!(modifier_weight >= 0.0 && modifier_weight <= 1.0))
        fail("modifier_weight = " + std::to_string(modifier_weight) + ": must be in [0, 1]");
    if (!(style_norm >= 0.0)) fail("style_norm = " + std::to_string(style_norm) + ": must be >= 0");
}

WordNetTextEncoder::WordNetTextEncoder(const WordNetEncoderConfig& config) : config_(config) {
    config_.Validate();
    if (config_.wordnet_dir.empty()) config_.wordnet_dir = WordNet::DefaultDir();
    wordnet_ = std::make_shared<const WordNet>(config_.wordnet_dir);
}

std::string WordNetTextEncoder::Describe() const {
    return "builtin (WordNet lexical encoder, " +
           std::to_string(config_.content_dim + config_.style_dim) + "-d, database " +
           config_.wordnet_dir + ")";
}

Eigen::VectorXf WordNetTextEncoder::SynsetEmbedding(uint32_t offset) const {
    Eigen::VectorXf e = Eigen::VectorXf::Zero(config_.content_dim);
    for (const auto& [ancestor, dist] : wordnet_->HypernymClosure(offset)) {
        const uint64_t seed =
            config_.seed ^ (0x9E3779B97F4A7C15ULL * (static_cast<uint64_t>(ancestor) + 1));
        e += static_cast<float>(std::pow(config_.hypernym_decay, dist)) *
             GaussianVector(seed, config_.content_dim);
    }
    return Normalized(e);
}

bool WordNetTextEncoder::IsPhysical(uint32_t offset) const {
    for (const auto& [ancestor, dist] : wordnet_->HypernymClosure(offset)) {
        if (ancestor == kPhysicalEntity) return true;
    }
    return false;
}

Eigen::VectorXf WordNetTextEncoder::LemmaEmbedding(const std::string& lemma) const {
    const std::vector<uint32_t>& senses = wordnet_->Senses(lemma);
    if (senses.empty()) return {};
    const std::vector<int> counts = wordnet_->SenseCounts(lemma);
    Eigen::VectorXf mix = Eigen::VectorXf::Zero(config_.content_dim);
    int first_physical = -1;
    for (size_t k = 0; k < senses.size(); ++k) {
        const bool physical = IsPhysical(senses[k]);
        if (physical && first_physical < 0) first_physical = static_cast<int>(k);
        if (counts[k] > 0) {
            const double w = counts[k] * (physical ? config_.physical_prior : 1.0);
            mix += static_cast<float>(w) * SynsetEmbedding(senses[k]);
        }
    }
    if (mix.squaredNorm() > 0.0f) return Normalized(mix);
    return SynsetEmbedding(senses[static_cast<size_t>(std::max(first_physical, 0))]);
}

bool WordNetTextEncoder::HasPhysicalSense(const std::string& lemma) const {
    const std::vector<uint32_t>& senses = wordnet_->Senses(lemma);
    return std::any_of(senses.begin(), senses.end(), [&](uint32_t s) { return IsPhysical(s); });
}

bool WordNetTextEncoder::HasPhysicalHead(const std::vector<std::string>& words) const {
    for (size_t begin = 1; begin < words.size(); ++begin) {
        const std::string lemma = FindLemma(std::vector<std::string>(
            words.begin() + static_cast<std::ptrdiff_t>(begin), words.end()));
        if (!lemma.empty()) return HasPhysicalSense(lemma);
    }
    return false;
}

std::string WordNetTextEncoder::FindLemma(const std::vector<std::string>& words) const {
    if (words.empty()) return {};
    std::vector<std::string> forms{Join(words, 0, words.size(), "_")};
    if (words.size() > 1) {
        forms.push_back(Join(words, 0, words.size(), "-"));
        forms.push_back(Join(words, 0, words.size(), ""));
    }
    for (const std::string& form : forms) {
        const std::vector<std::string> lemmas = wordnet_->Morphy(form);
        if (!lemmas.empty()) return lemmas.front();
    }
    return {};
}

ResolvedName WordNetTextEncoder::Resolve(const std::string& name) const {
    std::vector<std::string> words = NormalizedWords(name);
    ResolvedName r;
    const std::string whole = FindLemma(words);
    if (!whole.empty() &&
        (words.size() == 1 || HasPhysicalSense(whole) || !HasPhysicalHead(words))) {
        r.lemma = whole;
        r.content = LemmaEmbedding(whole);
        return r;
    }
    // "case of water bottles": the head comes before "of", so look at it as "water bottles case".
    const auto of = std::find(words.begin(), words.end(), "of");
    if (whole.empty() && of != words.begin() && of != words.end() && of + 1 != words.end()) {
        std::vector<std::string> reordered(of + 1, words.end());
        reordered.insert(reordered.end(), words.begin(), of);
        words = std::move(reordered);
    }
    // Head noun: the longest suffix collocation, or the longest known suffix of a single word.
    std::vector<std::string> modifiers;
    for (size_t begin = 1; begin < words.size() && r.lemma.empty(); ++begin) {
        r.lemma = FindLemma(std::vector<std::string>(
            words.begin() + static_cast<std::ptrdiff_t>(begin), words.end()));
        if (!r.lemma.empty())
            modifiers.assign(words.begin(), words.begin() + static_cast<std::ptrdiff_t>(begin));
    }
    if (r.lemma.empty() && words.size() == 1) {
        const std::string& w = words[0];
        for (size_t split = 3; split + 3 <= w.size() && r.lemma.empty(); ++split) {
            r.lemma = FindLemma({w.substr(split)});
            if (!r.lemma.empty()) modifiers = {w.substr(0, split)};
        }
    }
    if (r.lemma.empty()) {
        const uint64_t seed =
            core::Fnv1a64(Join(words, 0, words.size(), " "), config_.seed ^ 0xA5A5A5A5ULL);
        r.content = Normalized(GaussianVector(seed, config_.content_dim));
        r.note =
            "'" + name +
            "': not in WordNet; used a vector hashed from the name (no similarity to other names)";
        return r;
    }
    Eigen::VectorXf e = LemmaEmbedding(r.lemma);
    std::string used;
    for (const std::string& m : modifiers) {
        const std::string lemma = FindLemma({m});
        if (lemma.empty()) continue;
        e += static_cast<float>(config_.modifier_weight) * LemmaEmbedding(lemma);
        used += " + " + lemma;
    }
    r.content = Normalized(e);
    const std::string why = whole.empty() ? "not in WordNet as a whole"
                                          : "in WordNet only as the non-physical '" + whole + "'";
    r.note = "'" + name + "': " + why + "; used head noun '" + r.lemma + "'" +
             (used.empty() ? "" : " with modifier" + used);
    return r;
}

Eigen::VectorXf WordNetTextEncoder::StyleVector(const std::string& templ) const {
    const uint64_t seed = core::Fnv1a64(templ, config_.seed ^ 0x5717E5ULL);
    return static_cast<float>(config_.style_norm) *
           Normalized(GaussianVector(seed, config_.style_dim));
}

TextEmbeddings WordNetTextEncoder::Encode(const std::vector<std::string>& class_names,
                                          const std::vector<std::string>& templates) const {
    ValidateTemplates(templates);
    if (class_names.empty()) throw core::ConfigError("classes: at least one class name is needed");
    const int d = config_.content_dim + config_.style_dim;
    TextEmbeddings out;
    out.num_classes = static_cast<int64_t>(class_names.size());
    out.num_templates = static_cast<int64_t>(templates.size());
    out.rows.resize(out.num_classes * out.num_templates, d);
    std::vector<Eigen::VectorXf> styles;
    for (const std::string& t : templates) styles.push_back(StyleVector(t));
    for (int64_t c = 0; c < out.num_classes; ++c) {
        const ResolvedName r = Resolve(class_names[static_cast<size_t>(c)]);
        if (!r.note.empty()) out.notes.push_back(r.note);
        for (int64_t k = 0; k < out.num_templates; ++k) {
            auto row = out.rows.row(out.Index(c, k));
            row.head(config_.content_dim) = r.content.transpose();
            row.tail(config_.style_dim) = styles[static_cast<size_t>(k)].transpose();
        }
    }
    NormalizeRows(&out.rows);
    return out;
}

}  // namespace utto::models

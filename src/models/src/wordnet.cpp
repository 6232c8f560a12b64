#include "utto/models/wordnet.hpp"

#include <algorithm>
#include <array>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#include "utto/core/error.hpp"

namespace utto::models {
namespace {

std::string ReadFile(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in)
        throw core::FileError(path, "file",
                              "cannot open the WordNet database file (install wordnet-base)");
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

template <typename Fn>
void ForEachLine(const std::string& text, Fn&& fn) {
    size_t start = 0;
    while (start < text.size()) {
        size_t end = text.find('\n', start);
        if (end == std::string::npos) end = text.size();
        fn(std::string_view(text).substr(start, end - start));
        start = end + 1;
    }
}

std::vector<std::string_view> Split(std::string_view line) {
    std::vector<std::string_view> fields;
    size_t i = 0;
    while (i < line.size()) {
        while (i < line.size() && line[i] == ' ') ++i;
        const size_t j = std::min(line.find(' ', i), line.size());
        if (j > i) fields.push_back(line.substr(i, j - i));
        i = j;
    }
    return fields;
}

bool EndsWith(const std::string& s, const std::string& suffix) {
    return s.size() >= suffix.size() &&
           s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

std::string WordNet::DefaultDir() {
    if (const char* env = std::getenv("WNSEARCHDIR"); env != nullptr && *env != '\0') return env;
    return "/usr/share/wordnet";
}

WordNet::WordNet(const std::string& dir) : dir_(dir) {
    const std::string index_path = dir + "/index.noun";
    const std::string index_text = ReadFile(index_path);
    ForEachLine(index_text, [&](std::string_view line) {
        if (line.empty() || line[0] == ' ') return;  // licence header lines start with spaces
        const auto f = Split(line);
        // lemma pos synset_cnt p_cnt [ptr_symbol...] sense_cnt tagsense_cnt synset_offset...
        if (f.size() < 6)
            throw core::FileError(index_path, "line '" + std::string(line.substr(0, 40)) + "'",
                                  "too few fields");
        const int synsets = std::atoi(std::string(f[2]).c_str());
        const int pointers = std::atoi(std::string(f[3]).c_str());
        const size_t first = 4 + static_cast<size_t>(pointers) + 2;
        if (synsets <= 0 || first + static_cast<size_t>(synsets) > f.size()) {
            throw core::FileError(index_path, "lemma '" + std::string(f[0]) + "'",
                                  "synset count does not match the offsets");
        }
        std::vector<uint32_t> offsets;
        for (int s = 0; s < synsets; ++s) {
            offsets.push_back(static_cast<uint32_t>(
                std::strtoul(std::string(f[first + static_cast<size_t>(s)]).c_str(), nullptr, 10)));
        }
        index_.emplace(std::string(f[0]), std::move(offsets));
    });
    data_ = ReadFile(dir + "/data.noun");
    ForEachLine(ReadFile(dir + "/noun.exc"), [&](std::string_view line) {
        const auto f = Split(line);
        for (size_t k = 1; k < f.size(); ++k) exceptions_[std::string(f[0])].emplace_back(f[k]);
    });
    ForEachLine(ReadFile(dir + "/cntlist.rev"), [&](std::string_view line) {
        // sense_key sense_number tag_cnt, sense_key = lemma%ss_type:...; nouns have ss_type 1
        const auto f = Split(line);
        if (f.size() != 3) return;
        const size_t pct = f[0].find('%');
        if (pct == std::string_view::npos || pct + 1 >= f[0].size() || f[0][pct + 1] != '1') return;
        const int sense = std::atoi(std::string(f[1]).c_str());
        if (sense <= 0 || sense > 1000) return;
        auto& counts = counts_[std::string(f[0].substr(0, pct))];
        if (counts.size() < static_cast<size_t>(sense))
            counts.resize(static_cast<size_t>(sense), 0);
        counts[static_cast<size_t>(sense) - 1] += std::atoi(std::string(f[2]).c_str());
    });
}

const std::vector<uint32_t>& WordNet::Senses(const std::string& lemma) const {
    static const std::vector<uint32_t> kNone;
    const auto it = index_.find(lemma);
    return it == index_.end() ? kNone : it->second;
}

std::vector<int> WordNet::SenseCounts(const std::string& lemma) const {
    std::vector<int> counts(Senses(lemma).size(), 0);
    const auto it = counts_.find(lemma);
    if (it != counts_.end()) {
        for (size_t k = 0; k < counts.size() && k < it->second.size(); ++k)
            counts[k] = it->second[k];
    }
    return counts;
}

std::vector<std::string> WordNet::Morphy(const std::string& word) const {
    // Noun detachment rules of WordNet's morph.c: suffix -> ending.
    static const std::array<std::pair<const char*, const char*>, 8> kRules = {{
        {"s", ""},
        {"ses", "s"},
        {"xes", "x"},
        {"zes", "z"},
        {"ches", "ch"},
        {"shes", "sh"},
        {"men", "man"},
        {"ies", "y"},
    }};
    std::vector<std::string> found;
    auto add = [&](const std::string& lemma) {
        if (index_.count(lemma) != 0 && std::find(found.begin(), found.end(), lemma) == found.end())
            found.push_back(lemma);
    };
    add(word);
    if (const auto it = exceptions_.find(word); it != exceptions_.end()) {
        for (const std::string& base : it->second) add(base);
    }
    if (EndsWith(word, "ful")) {  // "boxesful" -> "boxful"
        for (const std::string& base : Morphy(word.substr(0, word.size() - 3))) add(base + "ful");
    }
    if (!EndsWith(word, "ss") && word.size() > 2) {
        for (const auto& [suffix, ending] : kRules) {
            if (EndsWith(word, suffix))
                add(word.substr(0, word.size() - std::char_traits<char>::length(suffix)) + ending);
        }
    }
    return found;
}

NounSynset WordNet::Synset(uint32_t offset) const {
    const std::string path = dir_ + "/data.noun";
    if (offset >= data_.size() || (offset > 0 && data_[offset - 1] != '\n')) {
        throw core::FileError(path, "synset offset " + std::to_string(offset),
                              "no synset starts there");
    }
    const size_t end = std::min(data_.find('\n', offset), data_.size());
    std::string_view line = std::string_view(data_).substr(offset, end - offset);
    line = line.substr(0, std::min(line.find(" | "), line.size()));
    const auto f = Split(line);
    // offset lex_filenum ss_type w_cnt(hex) {word lex_id} p_cnt {ptr offset pos src/tgt}
    if (f.size() < 4)
        throw core::FileError(path, "synset " + std::to_string(offset), "truncated line");
    NounSynset s;
    s.offset = offset;
    const auto words = static_cast<size_t>(std::strtoul(std::string(f[3]).c_str(), nullptr, 16));
    size_t k = 4;
    for (size_t w = 0; w < words && k + 1 < f.size(); ++w, k += 2) {
        std::string lemma(f[k]);
        std::transform(lemma.begin(), lemma.end(), lemma.begin(),
                       [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
        s.words.push_back(lemma);
    }
    if (k >= f.size())
        throw core::FileError(path, "synset " + std::to_string(offset), "missing pointer count");
    const auto pointers = static_cast<size_t>(std::atoi(std::string(f[k]).c_str()));
    ++k;
    for (size_t p = 0; p < pointers && k + 3 < f.size(); ++p, k += 4) {
        if ((f[k] == "@" || f[k] == "@i") && f[k + 2] == "n") {
            s.hypernyms.push_back(
                static_cast<uint32_t>(std::strtoul(std::string(f[k + 1]).c_str(), nullptr, 10)));
        }
    }
    return s;
}

std::vector<std::pair<uint32_t, int>> WordNet::HypernymClosure(uint32_t offset) const {
    std::map<uint32_t, int> dist{{offset, 0}};
    std::vector<uint32_t> frontier{offset};
    for (int d = 1; !frontier.empty() && d < 64; ++d) {
        std::vector<uint32_t> next;
        for (uint32_t s : frontier) {
            for (uint32_t h : Synset(s).hypernyms) {
                if (dist.emplace(h, d).second) next.push_back(h);
            }
        }
        frontier = std::move(next);
    }
    return {dist.begin(), dist.end()};
}

}  // namespace utto::models

#include "utto/models/wordnet.hpp"

#include <algorithm>
#include <array>
#include <cstdlib>
#include <filesystem>
#include <map>

#include "utto/core/error.hpp"

namespace utto::models {
namespace {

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

namespace {

std::string_view View(const io::MappedFile& f) {
    return {reinterpret_cast<const char*>(f.data()), f.size()};
}

io::MappedFile MapDatabaseFile(const std::string& path) {
    if (!std::filesystem::is_regular_file(path))
        throw core::FileError(path, "file",
                              "cannot open the WordNet database file (install wordnet-base)");
    return io::MappedFile(path);
}

/// The key of a line: the text before its first space.
std::string_view Key(std::string_view text, uint32_t start) {
    const size_t end = std::min(text.find_first_of(" \n", start), text.size());
    return text.substr(start, end - start);
}

/// Starts of the lines of `text` (those not starting with a space: the licence header), checked
/// to be sorted by their keys, as binary search needs (equal keys kept in file order: the first is
/// the one found, as a map filled in file order kept it).
std::vector<uint32_t> SortedLineStarts(std::string_view text, const std::string& path) {
    std::vector<uint32_t> starts;
    size_t at = 0;
    while (at < text.size()) {
        const size_t end = std::min(text.find('\n', at), text.size());
        if (end > at && text[at] != ' ') {
            if (!starts.empty() &&
                Key(text, static_cast<uint32_t>(at)) < Key(text, starts.back())) {
                throw core::FileError(
                    path, "line '" + std::string(Key(text, static_cast<uint32_t>(at))) + "'",
                    "out of order (the file must be sorted by its first field)");
            }
            starts.push_back(static_cast<uint32_t>(at));
        }
        at = end + 1;
    }
    return starts;
}

std::string_view LineAt(std::string_view text, uint32_t start) {
    return text.substr(start, std::min(text.find('\n', start), text.size()) - start);
}

}  // namespace

WordNet::WordNet(const std::string& dir) : dir_(dir) {
    const std::string index_path = dir + "/index.noun", counts_path = dir + "/cntlist.rev";
    index_file_ = MapDatabaseFile(index_path);
    data_file_ = MapDatabaseFile(dir + "/data.noun");
    counts_file_ = MapDatabaseFile(counts_path);
    data_ = View(data_file_);
    index_lines_ = SortedLineStarts(View(index_file_), index_path);
    counts_lines_ = SortedLineStarts(View(counts_file_), counts_path);
    const io::MappedFile exc = MapDatabaseFile(dir + "/noun.exc");
    ForEachLine(std::string(View(exc)), [&](std::string_view line) {
        const auto f = Split(line);
        for (size_t k = 1; k < f.size(); ++k) exceptions_[std::string(f[0])].emplace_back(f[k]);
    });
}

std::string_view WordNet::IndexLine(std::string_view lemma) const {
    const std::string_view text = View(index_file_);
    const auto it = std::lower_bound(
        index_lines_.begin(), index_lines_.end(), lemma,
        [&](uint32_t start, std::string_view key) { return Key(text, start) < key; });
    if (it == index_lines_.end() || Key(text, *it) != lemma) return {};
    return LineAt(text, *it);
}

const std::vector<uint32_t>& WordNet::Senses(const std::string& lemma) const {
    static const std::vector<uint32_t> kNone;
    const std::lock_guard<std::mutex> lock(cache_mutex_);
    if (const auto it = senses_.find(lemma); it != senses_.end()) return it->second;
    const std::string_view line = IndexLine(lemma);
    if (line.empty()) return kNone;
    const std::string index_path = dir_ + "/index.noun";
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
    return senses_.emplace(lemma, std::move(offsets)).first->second;
}

std::vector<int> WordNet::SenseCounts(const std::string& lemma) const {
    std::vector<int> counts(Senses(lemma).size(), 0);
    // sense_key sense_number tag_cnt, sense_key = lemma%ss_type:...; nouns have ss_type 1. The
    // lemma's keys are the lines from the first key >= "lemma%" while they start with it.
    const std::string_view text = View(counts_file_);
    const std::string prefix = lemma + "%";
    auto it = std::lower_bound(
        counts_lines_.begin(), counts_lines_.end(), std::string_view(prefix),
        [&](uint32_t start, std::string_view key) { return Key(text, start) < key; });
    for (; it != counts_lines_.end(); ++it) {
        const std::string_view key = Key(text, *it);
        if (key.substr(0, prefix.size()) != prefix) break;
        const auto f = Split(LineAt(text, *it));
        if (f.size() != 3 || key.size() <= prefix.size() || key[prefix.size()] != '1') continue;
        const int sense = std::atoi(std::string(f[1]).c_str());
        if (sense <= 0 || sense > 1000) continue;
        if (static_cast<size_t>(sense) <= counts.size())
            counts[static_cast<size_t>(sense) - 1] += std::atoi(std::string(f[2]).c_str());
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
        if (!IndexLine(lemma).empty() &&
            std::find(found.begin(), found.end(), lemma) == found.end())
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

#pragma once
// Read-only access to the noun part of a WordNet 3.0 database in WNDB text format (Debian
// `wordnet-base`: index.noun, data.noun, noun.exc, cntlist.rev). The files are mapped, not parsed
// up front: index.noun and cntlist.rev are sorted by their keys, so a lemma's line is found by a
// binary search and parsed on first use; synset offsets are byte offsets into data.noun.

#include <cstdint>
#include <mutex>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "utto/io/mapped_file.hpp"

namespace utto::models {

struct NounSynset {
    uint32_t offset = 0;
    std::vector<std::string> words;   ///< lemmas of the synset, lower case, '_' between words
    std::vector<uint32_t> hypernyms;  ///< "@" and "@i" pointers (class and instance hypernyms)
};

class WordNet {
  public:
    /// Maps `dir`/{index.noun,data.noun,noun.exc,cntlist.rev}; throws FileError when one is missing
    /// or index.noun / cntlist.rev is not sorted by its keys. A malformed line is a FileError when
    /// it is first looked up.
    explicit WordNet(const std::string& dir);

    /// The default database folder: $WNSEARCHDIR when set, else /usr/share/wordnet.
    static std::string DefaultDir();

    /// Synset offsets of a noun lemma in sense order (most frequent first); empty if absent.
    [[nodiscard]] const std::vector<uint32_t>& Senses(const std::string& lemma) const;
    /// Tagged-corpus frequency of each sense of `lemma` (same order as Senses; 0 when untagged).
    [[nodiscard]] std::vector<int> SenseCounts(const std::string& lemma) const;
    /// WordNet's morphy for nouns: lemmas in the index that `word` can be an inflection of
    /// (the word itself, noun.exc exceptions, then the detachment rules), without duplicates.
    [[nodiscard]] std::vector<std::string> Morphy(const std::string& word) const;
    /// Parses the synset at `offset`; throws FileError when no synset starts there.
    [[nodiscard]] NounSynset Synset(uint32_t offset) const;
    /// Hypernym closure of a synset: (ancestor, distance) with the shortest distance, itself at 0.
    [[nodiscard]] std::vector<std::pair<uint32_t, int>> HypernymClosure(uint32_t offset) const;

    [[nodiscard]] size_t NumLemmas() const { return index_lines_.size(); }

  private:
    /// The index.noun line of `lemma` (without its newline), empty when absent.
    [[nodiscard]] std::string_view IndexLine(std::string_view lemma) const;

    std::string dir_;
    io::MappedFile index_file_, data_file_, counts_file_;
    std::string_view data_;               ///< the whole of data.noun
    std::vector<uint32_t> index_lines_;   ///< start of every lemma line of index.noun, in order
    std::vector<uint32_t> counts_lines_;  ///< start of every line of cntlist.rev, in order
    std::unordered_map<std::string, std::vector<std::string>> exceptions_;
    mutable std::mutex cache_mutex_;  ///< Senses hands out references into senses_
    mutable std::unordered_map<std::string, std::vector<uint32_t>> senses_;
};

}  // namespace utto::models

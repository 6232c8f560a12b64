#pragma once
// Read-only access to the noun part of a WordNet 3.0 database in WNDB text format (Debian
// `wordnet-base`: index.noun, data.noun, noun.exc, cntlist.rev). Synset offsets are byte offsets
// into data.noun, so synsets are parsed on demand from the file held in memory.

#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

namespace utto::models {

struct NounSynset {
    uint32_t offset = 0;
    std::vector<std::string> words;   ///< lemmas of the synset, lower case, '_' between words
    std::vector<uint32_t> hypernyms;  ///< "@" and "@i" pointers (class and instance hypernyms)
};

class WordNet {
  public:
    /// Loads `dir`/{index.noun,data.noun,noun.exc,cntlist.rev}; throws FileError when missing.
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

    [[nodiscard]] size_t NumLemmas() const { return index_.size(); }

  private:
    std::string dir_;
    std::string data_;  ///< the whole of data.noun
    std::unordered_map<std::string, std::vector<uint32_t>> index_;
    std::unordered_map<std::string, std::vector<std::string>> exceptions_;
    std::unordered_map<std::string, std::vector<int>> counts_;  ///< lemma -> count per sense number
};

}  // namespace utto::models

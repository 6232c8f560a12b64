#pragma once
// CLIP's byte-level BPE tokenizer (Radford et al. 2021, "Learning Transferable Visual Models From
// Natural Language Supervision"; the algorithm of openai/CLIP's simple_tokenizer), written from its
// public description:
//   1. clean: HTML entities unescaped twice, whitespace runs collapsed to one space, trimmed,
//      lower-cased (ftfy's mojibake repair is not applied);
//   2. pre-tokenise left to right with CLIP's pattern: the special tokens, the contractions 's 't
//      're 've 'm 'll 'd, a run of letters, a single digit, or a run of other non-space characters;
//   3. map each UTF-8 byte of a piece to a printable code point (GPT-2's byte-to-unicode table),
//      append "</w>" to the last symbol and merge adjacent symbol pairs by their rank in the merge
//      list until no ranked pair is left;
//   4. look the symbols up in the vocabulary (256 bytes, 256 bytes+"</w>", the 48894 merges,
//      <|startoftext|> 49406, <|endoftext|> 49407).
// Letter/digit classes cover Latin, Greek, Cyrillic, Armenian, Hebrew, Arabic, Indic, Thai, CJK,
// kana and Hangul; lower-casing covers Latin, Greek and Cyrillic.

#include <cstdint>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

namespace utto::models {

class ClipTokenizer {
  public:
    static constexpr int64_t kStartToken = 49406;
    static constexpr int64_t kEndToken = 49407;
    static constexpr int kContextLength = 77;

    /// Loads the merge list from CLIP's gzipped vocabulary file (bpe_simple_vocab_16e6.txt.gz).
    explicit ClipTokenizer(const std::string& vocab_gz_path);

    /// Token ids of `text` without start/end tokens.
    [[nodiscard]] std::vector<int64_t> Encode(const std::string& text) const;

    /// [start] + Encode(text) + [end]; throws Error when longer than `context_length` unless
    /// `truncate`, which keeps the first context_length - 1 ids and ends with the end token.
    [[nodiscard]] std::vector<int64_t> EncodeWithSpecial(const std::string& text,
                                                         int context_length = kContextLength,
                                                         bool truncate = false) const;

    /// N x context_length ids (row-major), zero-padded, as clip.tokenize returns them.
    [[nodiscard]] std::vector<int64_t> Tokenize(const std::vector<std::string>& texts,
                                                int context_length = kContextLength,
                                                bool truncate = false) const;

    /// The vocabulary entry of an id (for diagnostics).
    [[nodiscard]] const std::string& Symbol(int64_t id) const {
        return vocab_[static_cast<size_t>(id)];
    }

  private:
    std::vector<std::string> Bpe(const std::string& piece) const;

    std::vector<std::string> byte_symbol_;  ///< 256 entries: byte -> UTF-8 of its code point
    std::vector<std::string> vocab_;
    std::unordered_map<std::string, int64_t> encoder_;
    std::unordered_map<std::string, int> ranks_;  ///< "first second" -> merge rank
};

/// CLIP's text clean-up (steps 1 of the header): unescape, collapse whitespace, trim, lower-case.
std::string ClipCleanText(const std::string& text);

/// CLIP's pre-tokenisation (step 2) of already cleaned text.
std::vector<std::string> ClipPreTokenize(const std::string& text);

}  // namespace utto::models

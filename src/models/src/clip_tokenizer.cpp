#include "utto/models/clip_tokenizer.hpp"

#include <zlib.h>

#include <array>
#include <limits>

#include "utto/core/error.hpp"
#include "utto/models/unicode_text.hpp"

namespace utto::models {
namespace {

constexpr int kNumMerges = 49152 - 256 - 2;  // lines 1..48894 of the vocabulary file

std::string ReadGzip(const std::string& path) {
    gzFile file = gzopen(path.c_str(), "rb");
    if (file == nullptr)
        throw core::FileError(path, "file", "cannot open the gzipped CLIP vocabulary");
    std::string data;
    std::array<char, 1 << 16> buffer{};
    int n = 0;
    while ((n = gzread(file, buffer.data(), static_cast<unsigned>(buffer.size()))) > 0) {
        data.append(buffer.data(), static_cast<size_t>(n));
    }
    const bool failed = n < 0;
    gzclose(file);
    if (failed) throw core::FileError(path, "gzip stream", "corrupt or not gzip data");
    return data;
}

/// GPT-2/CLIP byte-to-unicode table: printable bytes map to themselves, the others to 256+n.
std::vector<char32_t> ByteCodePoints() {
    std::vector<char32_t> cp(256, 0);
    std::vector<bool> printable(256, false);
    for (int b = '!'; b <= '~'; ++b) printable[static_cast<size_t>(b)] = true;
    for (int b = 0xA1; b <= 0xAC; ++b) printable[static_cast<size_t>(b)] = true;
    for (int b = 0xAE; b <= 0xFF; ++b) printable[static_cast<size_t>(b)] = true;
    char32_t next = 256;
    for (int b = 0; b < 256; ++b) {
        cp[static_cast<size_t>(b)] =
            printable[static_cast<size_t>(b)] ? static_cast<char32_t>(b) : next++;
    }
    return cp;
}

/// Vocabulary order of the byte symbols: the printable bytes in increasing order, then the rest.
std::vector<int> ByteOrder() {
    std::vector<int> order;
    auto printable = [](int b) {
        return (b >= '!' && b <= '~') || (b >= 0xA1 && b <= 0xAC) || b >= 0xAE;
    };
    for (int b = 0; b < 256; ++b) {
        if (printable(b)) order.push_back(b);
    }
    for (int b = 0; b < 256; ++b) {
        if (!printable(b)) order.push_back(b);
    }
    return order;
}

bool StartsWith(const std::vector<char32_t>& s, size_t i, const char* lit) {
    for (size_t k = 0; lit[k] != '\0'; ++k) {
        if (i + k >= s.size() ||
            s[i + k] != static_cast<char32_t>(static_cast<unsigned char>(lit[k])))
            return false;
    }
    return true;
}

}  // namespace

std::string ClipCleanText(const std::string& text) {
    const std::string unescaped = UnescapeHtml(UnescapeHtml(text));
    const std::vector<char32_t> cps = DecodeUtf8(unescaped);
    std::vector<char32_t> out;
    out.reserve(cps.size());
    bool pending_space = false;
    for (char32_t cp : cps) {
        if (IsUnicodeSpace(cp)) {
            pending_space = !out.empty();
            continue;
        }
        if (pending_space) out.push_back(U' ');
        pending_space = false;
        AppendLower(cp, &out);
    }
    return EncodeUtf8(out);
}

std::vector<std::string> ClipPreTokenize(const std::string& text) {
    static const std::array<const char*, 9> kSpecial = {
        "<|startoftext|>", "<|endoftext|>", "'s", "'t", "'re", "'ve", "'m", "'ll", "'d"};
    const std::vector<char32_t> s = DecodeUtf8(text);
    std::vector<std::string> pieces;
    size_t i = 0;
    while (i < s.size()) {
        size_t end = i;
        for (const char* lit : kSpecial) {
            if (StartsWith(s, i, lit)) {
                end = i + std::char_traits<char>::length(lit);
                break;
            }
        }
        if (end == i) {
            if (IsUnicodeLetter(s[i])) {
                while (end < s.size() && IsUnicodeLetter(s[end])) ++end;
            } else if (IsUnicodeNumber(s[i])) {
                end = i + 1;
            } else if (!IsUnicodeSpace(s[i])) {
                while (end < s.size() && !IsUnicodeSpace(s[end]) && !IsUnicodeLetter(s[end]) &&
                       !IsUnicodeNumber(s[end])) {
                    ++end;
                }
            }
        }
        if (end == i) {
            ++i;
            continue;
        }
        pieces.push_back(
            EncodeUtf8(std::vector<char32_t>(s.begin() + static_cast<std::ptrdiff_t>(i),
                                             s.begin() + static_cast<std::ptrdiff_t>(end))));
        i = end;
    }
    return pieces;
}

ClipTokenizer::ClipTokenizer(const std::string& vocab_gz_path) {
    const std::string text = ReadGzip(vocab_gz_path);
    const std::vector<char32_t> cps = ByteCodePoints();
    byte_symbol_.resize(256);
    for (size_t b = 0; b < 256; ++b) {
        byte_symbol_[b].clear();
        AppendUtf8(cps[b], &byte_symbol_[b]);
    }
    const std::vector<int> order = ByteOrder();
    for (int b : order) vocab_.push_back(byte_symbol_[static_cast<size_t>(b)]);
    for (int b : order) vocab_.push_back(byte_symbol_[static_cast<size_t>(b)] + "</w>");

    size_t pos = text.find('\n');  // line 0 is the "#version" header
    int line_no = 1;
    while (line_no <= kNumMerges) {
        if (pos == std::string::npos) {
            throw core::FileError(vocab_gz_path, "merges",
                                  "expected " + std::to_string(kNumMerges) +
                                      " merge lines, the file ends at line " +
                                      std::to_string(line_no));
        }
        const size_t start = pos + 1;
        pos = text.find('\n', start);
        const std::string line =
            text.substr(start, pos == std::string::npos ? std::string::npos : pos - start);
        const size_t space = line.find(' ');
        if (space == std::string::npos || space == 0 || space + 1 >= line.size() ||
            line.find(' ', space + 1) != std::string::npos) {
            throw core::FileError(vocab_gz_path, "line " + std::to_string(line_no + 1),
                                  "expected two symbols: '" + line + "'");
        }
        ranks_.emplace(line, line_no - 1);
        vocab_.push_back(line.substr(0, space) + line.substr(space + 1));
        ++line_no;
    }
    vocab_.emplace_back("<|startoftext|>");
    vocab_.emplace_back("<|endoftext|>");
    for (size_t id = 0; id < vocab_.size(); ++id)
        encoder_.emplace(vocab_[id], static_cast<int64_t>(id));
}

std::vector<std::string> ClipTokenizer::Bpe(const std::string& piece) const {
    if (piece == "<|startoftext|>" || piece == "<|endoftext|>") return {piece};
    std::vector<std::string> word;
    for (unsigned char b : piece) word.push_back(byte_symbol_[b]);
    word.back() += "</w>";
    while (word.size() > 1) {
        int best = std::numeric_limits<int>::max();
        size_t best_at = 0;
        for (size_t k = 0; k + 1 < word.size(); ++k) {
            const auto it = ranks_.find(word[k] + " " + word[k + 1]);
            if (it != ranks_.end() && it->second < best) best = it->second, best_at = k;
        }
        if (best == std::numeric_limits<int>::max()) break;
        const std::string first = word[best_at];
        const std::string second = word[best_at + 1];
        std::vector<std::string> merged;
        merged.reserve(word.size());
        for (size_t k = 0; k < word.size(); ++k) {
            if (k + 1 < word.size() && word[k] == first && word[k + 1] == second) {
                merged.push_back(first + second);
                ++k;
            } else {
                merged.push_back(word[k]);
            }
        }
        word = std::move(merged);
    }
    return word;
}

std::vector<int64_t> ClipTokenizer::Encode(const std::string& text) const {
    std::vector<int64_t> ids;
    for (const std::string& piece : ClipPreTokenize(ClipCleanText(text))) {
        for (const std::string& symbol : Bpe(piece)) {
            const auto it = encoder_.find(symbol);
            if (it == encoder_.end())
                throw core::Error("CLIP tokenizer: symbol '" + symbol +
                                  "' is not in the vocabulary");
            ids.push_back(it->second);
        }
    }
    return ids;
}

std::vector<int64_t> ClipTokenizer::EncodeWithSpecial(const std::string& text, int context_length,
                                                      bool truncate) const {
    std::vector<int64_t> ids{kStartToken};
    const std::vector<int64_t> body = Encode(text);
    ids.insert(ids.end(), body.begin(), body.end());
    ids.push_back(kEndToken);
    if (static_cast<int>(ids.size()) > context_length) {
        if (!truncate) {
            throw core::Error("CLIP tokenizer: '" + text + "' has " + std::to_string(ids.size()) +
                              " tokens, more than the context length " +
                              std::to_string(context_length));
        }
        ids.resize(static_cast<size_t>(context_length));
        ids.back() = kEndToken;
    }
    return ids;
}

std::vector<int64_t> ClipTokenizer::Tokenize(const std::vector<std::string>& texts,
                                             int context_length, bool truncate) const {
    std::vector<int64_t> out(texts.size() * static_cast<size_t>(context_length), 0);
    for (size_t n = 0; n < texts.size(); ++n) {
        const std::vector<int64_t> ids = EncodeWithSpecial(texts[n], context_length, truncate);
        std::copy(
            ids.begin(), ids.end(),
            out.begin() + static_cast<std::ptrdiff_t>(n * static_cast<size_t>(context_length)));
    }
    return out;
}

}  // namespace utto::models

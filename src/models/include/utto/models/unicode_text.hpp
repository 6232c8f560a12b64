#pragma once
// Small Unicode helpers for the CLIP tokenizer: UTF-8 decoding, character classes, lower-casing.
// The tables cover the scripts listed in clip_tokenizer.hpp; other code points are "other".

#include <cstdint>
#include <string>
#include <vector>

namespace utto::models {

/// Decodes UTF-8; each invalid byte becomes U+FFFD.
std::vector<char32_t> DecodeUtf8(const std::string& text);
/// Appends the UTF-8 encoding of `cp` to `out`.
void AppendUtf8(char32_t cp, std::string* out);
/// Encodes code points as UTF-8.
std::string EncodeUtf8(const std::vector<char32_t>& cps);

/// True for Unicode white space (Python's str.isspace).
bool IsUnicodeSpace(char32_t cp);
/// True for letters (\p{L}) in the covered scripts.
bool IsUnicodeLetter(char32_t cp);
/// True for numbers (\p{N}): decimal digits, superscripts, fractions, circled numbers.
bool IsUnicodeNumber(char32_t cp);
/// Lower-cases Latin, Greek, Cyrillic and Armenian capitals; appends the result (İ gives "i̇").
void AppendLower(char32_t cp, std::vector<char32_t>* out);

/// Replaces HTML character references: &amp; &lt; &gt; &quot; &apos; &nbsp; and numeric ones.
std::string UnescapeHtml(const std::string& text);

}  // namespace utto::models

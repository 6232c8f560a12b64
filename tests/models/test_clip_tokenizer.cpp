#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "../common/data_dir.hpp"
#include "../common/temp_dir.hpp"
#include "utto/core/error.hpp"
#include "utto/models/clip_tokenizer.hpp"

namespace utto::models {
namespace {

std::string VocabPath() { return testing::DataDir() + "/clip/bpe_simple_vocab_16e6.txt.gz"; }

const ClipTokenizer& Tokenizer() {
    static const ClipTokenizer tokenizer(VocabPath());
    return tokenizer;
}

struct Pair {
    std::string input;
    std::vector<int64_t> ids;
};

std::vector<Pair> ReferencePairs() {
    const std::string path = testing::DataDir() + "/clip/clip_tokenizer_reference_pairs.tsv";
    std::ifstream in(path);
    EXPECT_TRUE(in) << path;
    std::vector<Pair> pairs;
    std::string line;
    while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#') continue;
        const size_t tab = line.find('\t');
        const size_t tab2 = line.find('\t', tab + 1);
        Pair p;
        p.input = nlohmann::json::parse(line.substr(0, tab)).get<std::string>();
        std::istringstream ids(line.substr(tab + 1, tab2 - tab - 1));
        int64_t id = 0;
        while (ids >> id) p.ids.push_back(id);
        pairs.push_back(p);
    }
    return pairs;
}

TEST(ClipTokenizer, MatchesAll37ReferencePairs) {
    UTTO_REQUIRE_DATA("clip/bpe_simple_vocab_16e6.txt.gz");
    const std::vector<Pair> pairs = ReferencePairs();
    ASSERT_EQ(pairs.size(), 37u);
    int matched = 0;
    for (const Pair& p : pairs) {
        const std::vector<int64_t> got = Tokenizer().EncodeWithSpecial(p.input);
        EXPECT_EQ(got, p.ids) << "input: " << nlohmann::json(p.input).dump();
        matched += got == p.ids ? 1 : 0;
    }
    EXPECT_EQ(matched, 37);
}

TEST(ClipTokenizer, VocabularyLayout) {
    UTTO_REQUIRE_DATA("clip/bpe_simple_vocab_16e6.txt.gz");
    EXPECT_EQ(Tokenizer().Symbol(ClipTokenizer::kStartToken), "<|startoftext|>");
    EXPECT_EQ(Tokenizer().Symbol(ClipTokenizer::kEndToken), "<|endoftext|>");
    EXPECT_EQ(Tokenizer().Symbol(0), "!");
    EXPECT_EQ(Tokenizer().Symbol(256), "!</w>");
    EXPECT_EQ(Tokenizer().Symbol(320), "a</w>");
}

TEST(ClipTokenizer, CleanAndPreTokenize) {
    EXPECT_EQ(ClipCleanText("  A&amp;amp;B \t\n ÉTÉ  "), "a&b été");
    EXPECT_EQ(ClipPreTokenize("it's 12 cats!!"),
              (std::vector<std::string>{"it", "'s", "1", "2", "cats", "!!"}));
}

TEST(ClipTokenizer, TokenizePadsAndTruncates) {
    UTTO_REQUIRE_DATA("clip/bpe_simple_vocab_16e6.txt.gz");
    const std::vector<int64_t> t = Tokenizer().Tokenize({"a dog", ""});
    ASSERT_EQ(t.size(), 2u * 77u);
    EXPECT_EQ(std::vector<int64_t>(t.begin(), t.begin() + 5),
              (std::vector<int64_t>{49406, 320, 1929, 49407, 0}));
    EXPECT_EQ(t[77], 49406);
    EXPECT_EQ(t[78], 49407);
    EXPECT_EQ(t[79], 0);
    std::string longtext;
    for (int i = 0; i < 100; ++i) longtext += "dog ";
    EXPECT_THROW((void)Tokenizer().EncodeWithSpecial(longtext), core::Error);
    const std::vector<int64_t> cut = Tokenizer().EncodeWithSpecial(longtext, 77, true);
    ASSERT_EQ(cut.size(), 77u);
    EXPECT_EQ(cut[1], 1929);
    EXPECT_EQ(cut.back(), ClipTokenizer::kEndToken);
}

TEST(ClipTokenizer, BadVocabularyIsAFileError) {
    testing::TempDir dir;
    testing::WriteBytes(dir.File("v.txt.gz"), "not gzip at all");
    EXPECT_THROW(ClipTokenizer(dir.File("v.txt.gz")), core::FileError);
    EXPECT_THROW(ClipTokenizer(dir.File("missing.gz")), core::FileError);
}

}  // namespace
}  // namespace utto::models

#include <gtest/gtest.h>

#include "../common/temp_dir.hpp"
#include "utto/core/error.hpp"
#include "utto/core/random.hpp"
#include "utto/models/prompt_templates.hpp"
#include "utto/models/wordnet_text_encoder.hpp"

namespace utto::models {
namespace {

const WordNetTextEncoder& Encoder() {
    static const WordNetTextEncoder encoder;
    return encoder;
}

float Cos(const std::string& a, const std::string& b) {
    return Encoder().Resolve(a).content.dot(Encoder().Resolve(b).content);
}

const std::vector<std::string> kScanNet20 = {
    "wall",         "floor",          "cabinet",   "bed",     "chair",   "sofa",          "table",
    "door",         "window",         "bookshelf", "picture", "counter", "desk",          "curtain",
    "refrigerator", "shower curtain", "toilet",    "sink",    "bathtub", "otherfurniture"};

/// A tiny WordNet folder: index.noun with `index` after a licence line, data.noun with two
/// synsets, an empty noun.exc, and cntlist.rev with `counts`.
std::string TinyWordNet(const testing::TempDir& dir, const std::string& index,
                        const std::string& counts) {
    testing::WriteBytes(dir.File("index.noun"), "  1 licence text\n" + index);
    testing::WriteBytes(dir.File("data.noun"),
                        "00000000 03 n 01 apple 0 000 | a fruit\n"
                        "00000039 03 n 01 box 0 000 | a container\n");
    testing::WriteBytes(dir.File("noun.exc"), "");
    testing::WriteBytes(dir.File("cntlist.rev"), counts);
    return dir.File("");
}

TEST(WordNet, SortedFilesAreSearchedAndMalformedLinesFailWhenLookedUp) {
    testing::TempDir dir;
    const WordNet wn(TinyWordNet(dir,
                                 "apple n 1 0 1 0 00000000\n"
                                 "bad n x\n"
                                 "box n 1 0 1 1 00000039\n",
                                 "apple%1:13:00:: 1 7\napple%1:13:00:: 1 2\nbox%2:35:00:: 1 9\n"));
    EXPECT_EQ(wn.NumLemmas(), 3u);
    EXPECT_EQ(wn.Senses("apple"), (std::vector<uint32_t>{0}));
    EXPECT_EQ(wn.Senses("box"), (std::vector<uint32_t>{39}));
    EXPECT_TRUE(wn.Senses("ap").empty());
    EXPECT_TRUE(wn.Senses("zebra").empty());
    EXPECT_EQ(wn.SenseCounts("apple"), (std::vector<int>{9}));  // both noun lines summed
    EXPECT_EQ(wn.SenseCounts("box"), (std::vector<int>{0}));    // a verb sense key only
    EXPECT_EQ(wn.Synset(39).words, (std::vector<std::string>{"box"}));
    EXPECT_THROW((void)wn.Senses("bad"), core::FileError);
}

TEST(WordNet, AnUnsortedIndexIsAFileError) {
    testing::TempDir dir;
    EXPECT_THROW(
        WordNet(TinyWordNet(dir, "box n 1 0 1 0 00000039\napple n 1 0 1 0 00000000\n", "")),
        core::FileError);
}

TEST(WordNet, MorphyHandlesPluralsAndExceptions) {
    const WordNet& wn = Encoder().wordnet();
    EXPECT_EQ(wn.Morphy("chairs"), (std::vector<std::string>{"chair"}));
    EXPECT_EQ(wn.Morphy("boxes").front(), "box");
    EXPECT_EQ(wn.Morphy("shelves").front(), "shelf");       // noun.exc
    const std::vector<std::string> men = wn.Morphy("men");  // "men" is itself a noun lemma too
    EXPECT_NE(std::find(men.begin(), men.end(), "man"), men.end());
    EXPECT_EQ(wn.Morphy("glass"), (std::vector<std::string>{"glass"}));
    EXPECT_TRUE(wn.Morphy("qwzx").empty());
}

TEST(WordNet, SynsetsAndClosure) {
    const WordNet& wn = Encoder().wordnet();
    ASSERT_EQ(wn.Senses("sofa").size(), 1u);
    EXPECT_EQ(wn.Senses("sofa")[0], wn.Senses("couch")[0]);
    const NounSynset sofa = wn.Synset(wn.Senses("sofa")[0]);
    EXPECT_NE(std::find(sofa.words.begin(), sofa.words.end(), "lounge"), sofa.words.end());
    bool has_furniture = false;
    for (const auto& [a, d] : wn.HypernymClosure(sofa.offset)) {
        if (a == wn.Senses("furniture")[0]) has_furniture = d >= 2;
    }
    EXPECT_TRUE(has_furniture);
    EXPECT_THROW((void)wn.Synset(sofa.offset + 1), core::FileError);
    EXPECT_THROW(WordNet("/nonexistent/wordnet"), core::FileError);
}

TEST(WordNetTextEncoder, SynonymsAreIdentical) {
    const ResolvedName couch = Encoder().Resolve("couch");
    const ResolvedName sofa = Encoder().Resolve("sofa");
    EXPECT_TRUE(couch.note.empty());
    EXPECT_EQ(couch.content, sofa.content);
    const TextEmbeddings e = Encoder().Encode({"couch", "sofa"}, ClipImageNetTemplates());
    EXPECT_EQ(e.rows.row(e.Index(0, 5)), e.rows.row(e.Index(1, 5)));
}

TEST(WordNetTextEncoder, HierarchyNeighboursAreClose) {
    EXPECT_GT(Cos("armchair", "chair"), Cos("armchair", "bathtub"));
    EXPECT_GT(Cos("nightstand", "table"), Cos("nightstand", "toilet"));
    EXPECT_GT(Cos("chair", "stool"), Cos("chair", "wall"));
    EXPECT_GT(Cos("sink", "bathtub"), Cos("sink", "bed"));
    std::cout << "cos(armchair, chair) = " << Cos("armchair", "chair")
              << "  cos(armchair, bathtub) = " << Cos("armchair", "bathtub") << "\n"
              << "cos(nightstand, table) = " << Cos("nightstand", "table")
              << "  cos(nightstand, toilet) = " << Cos("nightstand", "toilet") << "\n";
}

TEST(WordNetTextEncoder, CollocationsMorphologyAndFallbacks) {
    const ResolvedName sc = Encoder().Resolve("Shower Curtain");
    EXPECT_EQ(sc.lemma, "shower_curtain");
    EXPECT_TRUE(sc.note.empty());
    EXPECT_EQ(Encoder().Resolve("shower curtains").content, sc.content);
    EXPECT_NE(sc.content, Encoder().Resolve("curtain").content);
    EXPECT_EQ(Encoder().Resolve("chairs").content, Encoder().Resolve("chair").content);
    const ResolvedName other = Encoder().Resolve("otherfurniture");
    EXPECT_EQ(other.lemma, "furniture");
    EXPECT_FALSE(other.note.empty());
    const ResolvedName kc = Encoder().Resolve("kitchen cabinet");  // WordNet: only the advisers
    EXPECT_EQ(kc.lemma, "cabinet");
    EXPECT_NE(kc.note.find("non-physical"), std::string::npos) << kc.note;
    EXPECT_EQ(Encoder().Resolve("case of water bottles").lemma, "case");
    EXPECT_EQ(Encoder().Resolve("coat of arms").lemma, "coat_of_arms");
    const ResolvedName tv = Encoder().Resolve("tv stand");
    EXPECT_EQ(tv.lemma, "stand");
    EXPECT_GT(kc.content.dot(Encoder().Resolve("cabinet").content), 0.8f);
    const ResolvedName junk = Encoder().Resolve("zqxjv");
    EXPECT_TRUE(junk.lemma.empty());
    EXPECT_NE(junk.note.find("hashed"), std::string::npos);
    EXPECT_NEAR(junk.content.norm(), 1.0f, 1e-5f);
    const TextEmbeddings e = Encoder().Encode({"chair", "zqxjv"}, SingleSceneTemplate());
    ASSERT_EQ(e.notes.size(), 1u);
}

TEST(WordNetTextEncoder, DeterministicAcrossInstances) {
    const WordNetTextEncoder second;
    const TextEmbeddings a = Encoder().Encode(kScanNet20, ClipSevenTemplates());
    const TextEmbeddings b = second.Encode(kScanNet20, ClipSevenTemplates());
    EXPECT_EQ(a.rows, b.rows);
    // Pinned values: platform-independent generator, so these must not drift.
    EXPECT_EQ(core::Rng(1).Next(), 0x910A2DEC89025CC1ULL);
    EXPECT_EQ(a.rows.rows(), 20 * 7);
    EXPECT_EQ(a.Dim(), 256);
    for (Eigen::Index r = 0; r < a.rows.rows(); ++r) EXPECT_NEAR(a.rows.row(r).norm(), 1.0f, 1e-5f);
}

TEST(WordNetTextEncoder, TemplatesDoNotChangeTheWinningClass) {
    const auto single = Encoder().Encode(kScanNet20, SingleSceneTemplate()).Prototypes();
    const auto ensemble = Encoder().Encode(kScanNet20, ClipImageNetTemplates()).Prototypes();
    const auto bare = Encoder().Encode(kScanNet20, {"{}"}).Prototypes();
    core::Rng rng(7);
    int differ = 0;
    std::vector<int> wins(kScanNet20.size(), 0);
    for (int trial = 0; trial < 2000; ++trial) {
        Eigen::RowVectorXf h = Eigen::RowVectorXf::Zero(256);
        for (int k = 0; k < 224; ++k) h[k] = static_cast<float>(rng.NormalFromOpenUnits());
        Eigen::Index a = 0, b = 0, c = 0;
        (single * h.transpose()).maxCoeff(&a);
        (ensemble * h.transpose()).maxCoeff(&b);
        (bare * h.transpose()).maxCoeff(&c);
        differ += (a != b || a != c) ? 1 : 0;
        ++wins[static_cast<size_t>(a)];
    }
    EXPECT_EQ(differ, 0);
    int classes_won = 0;
    for (int w : wins) classes_won += w > 0 ? 1 : 0;
    EXPECT_GT(classes_won, 10);  // the features are not all won by one class
    // The style part does change the embedding: templates are not ignored altogether.
    EXPECT_GT((single - bare).norm(), 1e-3f);
}

TEST(WordNetTextEncoder, BadInputs) {
    EXPECT_THROW((void)Encoder().Encode({"chair"}, {"no placeholder"}), core::ConfigError);
    EXPECT_THROW((void)Encoder().Encode({}, SingleSceneTemplate()), core::ConfigError);
    WordNetEncoderConfig bad;
    bad.hypernym_decay = 1.5;
    EXPECT_THROW(bad.Validate(), core::ConfigError);
}

}  // namespace
}  // namespace utto::models

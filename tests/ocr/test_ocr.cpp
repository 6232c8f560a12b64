// OCR: the similarity measures against hand-computed cases, Tesseract on the reference images of
// ../shared/data/ocr/tesseract against their ground-truth text, and `utto ocr`'s errors.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "../common/data_dir.hpp"
#include "../common/temp_dir.hpp"
#include "utto/core/error.hpp"
#include "utto/ocr/ocr.hpp"

namespace utto::ocr {
namespace {

TEST(Levenshtein, HandComputedCases) {
    EXPECT_EQ(Levenshtein("", ""), 0u);
    EXPECT_EQ(Levenshtein("abc", ""), 3u);
    EXPECT_EQ(Levenshtein("", "ab"), 2u);
    EXPECT_EQ(Levenshtein("kitten", "sitting"), 3u);    // k->s, e->i, +g
    EXPECT_EQ(Levenshtein("flaw", "lawn"), 2u);         // -f, +n
    EXPECT_EQ(Levenshtein("ab", "ba"), 2u);             // no transpositions in Levenshtein
    EXPECT_EQ(Levenshtein("caf\xc3\xa9", "cafe"), 1u);  // code points, not bytes: e-acute is one
    EXPECT_EQ(Levenshtein("sitting", "kitten"), 3u);    // symmetric
}

TEST(CharacterSimilarity, YujianBoNormalisation) {
    EXPECT_DOUBLE_EQ(CharacterSimilarity("", ""), 1.0);
    EXPECT_DOUBLE_EQ(CharacterSimilarity("abc", "abc"), 1.0);
    EXPECT_DOUBLE_EQ(CharacterSimilarity("abc", ""), 0.0);  // 2*3 / (3 + 0 + 3)
    // kitten/sitting: d = 3, 2*3 / (6 + 7 + 3) = 0.375
    EXPECT_DOUBLE_EQ(CharacterSimilarity("kitten", "sitting"), 1.0 - 0.375);
    // abcd/abxd: d = 1, 2 / (4 + 4 + 1)
    EXPECT_DOUBLE_EQ(CharacterSimilarity("abcd", "abxd"), 1.0 - 2.0 / 9.0);
    EXPECT_DOUBLE_EQ(CharacterSimilarity("abcd", "wxyz"), 1.0 - 8.0 / 12.0);  // d = 4
}

TEST(NormaliseWhitespace, CollapsesRunsAndTrims) {
    EXPECT_EQ(NormaliseWhitespace("  a \t b\n\nc  "), "a b c");
    EXPECT_EQ(NormaliseWhitespace(""), "");
    EXPECT_EQ(NormaliseWhitespace(" \n "), "");
    EXPECT_EQ(NormaliseWhitespace("x\xc2\xa0y"), "x y");  // no-break space is white space
}

TEST(KeepConfident, DropsLinesBelowTheThreshold) {
    OcrResult r;
    r.lines = {{"a", {}, 0.99}, {"b", {}, 0.5}, {"c", {}, 0.95}};
    const OcrResult kept = KeepConfident(r, 0.95);
    ASSERT_EQ(kept.lines.size(), 2u);
    EXPECT_EQ(kept.lines[0].text, "a");
    EXPECT_EQ(kept.lines[1].text, "c");
}

std::string ReadText(const std::string& path) {
    std::ifstream in(path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

std::string JoinLines(const OcrResult& r) {
    std::string all;
    for (const TextLine& l : r.lines) all += l.text + "\n";
    return all;
}

TEST(Tesseract, ReadsTheReferenceImagesToTheirText) {
    UTTO_REQUIRE_DATA("ocr/tesseract/phototest.tif");
    const auto engine = MakeOcrEngine("tesseract");
    for (const std::string name : {"phototest", "eurotext"}) {
        const std::string dir = testing::DataDir() + "/ocr/tesseract/";
        const OcrResult r = engine->Read(dir + name + ".tif");
        EXPECT_EQ(r.engine, "tesseract");
        EXPECT_FALSE(r.version.empty());
        ASSERT_FALSE(r.lines.empty()) << name;
        for (const TextLine& l : r.lines) {
            EXPECT_GE(l.confidence, 0.0);
            EXPECT_LE(l.confidence, 1.0);
            EXPECT_GT(l.box[2], 0);
            EXPECT_GT(l.box[3], 0);
        }
        const double similarity = CharacterSimilarity(
            NormaliseWhitespace(JoinLines(r)), NormaliseWhitespace(ReadText(dir + name + ".txt")));
        std::printf("%s: %zu lines, character similarity %.3f\n", name.c_str(), r.lines.size(),
                    similarity);
        EXPECT_GE(similarity, 0.9) << name;
    }
}

TEST(Ppocr, ReadsTheReferenceImagesInOneRun) {
    UTTO_REQUIRE_DATA("ocr/tesseract/phototest.tif");
    const std::string dir = testing::DataDir() + "/ocr/tesseract/";
    std::unique_ptr<OcrEngine> engine;
    try {
        engine = MakeOcrEngine("ppocr");
    } catch (const core::FileError& e) {
        GTEST_SKIP() << "the ppocr engine is not installed (scripts/install-deps.sh runs npm ci in "
                        "tools/ppocr when node and npm exist): "
                     << e.what();
    }
    const std::vector<OcrResult> rs =
        engine->ReadMany({dir + "phototest.tif", dir + "eurotext.tif"});
    ASSERT_EQ(rs.size(), 2U);
    const double photo = CharacterSimilarity(NormaliseWhitespace(JoinLines(rs[0])),
                                             NormaliseWhitespace(ReadText(dir + "phototest.txt")));
    std::printf("ppocr phototest: %zu lines, character similarity %.3f\n", rs[0].lines.size(),
                photo);
    EXPECT_EQ(rs[0].engine, "ppocr");
    EXPECT_NE(rs[0].version.find("PP-OCRv4"), std::string::npos);
    EXPECT_GE(photo, 0.9);
    EXPECT_FALSE(rs[1].lines.empty());
    for (const OcrResult& r : rs)
        for (const TextLine& l : r.lines) {
            EXPECT_GE(l.confidence, 0.0);
            EXPECT_LE(l.confidence, 1.0);
            EXPECT_GT(l.box[2], 0);
        }
    EXPECT_THROW((void)engine->Read(dir + "no-such-image.png"), core::FileError);
}

TEST(Ppocr, AMissingInstallationNamesWhatToDo) {
    setenv("UTTO_PPOCR_DIR", "/nonexistent/ppocr", 1);
    try {
        (void)MakeOcrEngine("ppocr");
        ADD_FAILURE() << "a missing ppocr adapter is an error";
    } catch (const core::FileError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("/nonexistent/ppocr"), std::string::npos) << what;
        EXPECT_NE(what.find("install-deps"), std::string::npos) << what;
        EXPECT_NE(what.find("UTTO_PPOCR_DIR"), std::string::npos) << what;
    }
    unsetenv("UTTO_PPOCR_DIR");
}

int RunUtto(const std::string& args) {
    const int status =
        std::system((std::string(UTTO_BINARY) + " --quiet " + args + " 2>/dev/null").c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(OcrCommand, BadInputExits2AndWritesNothing) {
    testing::TempDir dir;
    const std::string junk = dir.File("junk.png"), out = dir.File("out.json");
    testing::WriteBytes(junk, "not an image at all");
    EXPECT_EQ(RunUtto("ocr --image " + junk + " --out " + out), 2);
    EXPECT_FALSE(std::filesystem::exists(out));
    EXPECT_EQ(RunUtto("ocr --image " + dir.File("missing.png") + " --out " + out), 2);
    EXPECT_EQ(RunUtto("ocr --image " + junk + " --engine nosuch --out " + out), 2);
    EXPECT_EQ(RunUtto("ocr --image " + junk + " --min-confidence 2 --out " + out), 2);
    EXPECT_EQ(RunUtto("ocr --image " + junk + " --layout column --out " + out), 2);
    EXPECT_FALSE(std::filesystem::exists(out));
    EXPECT_THROW((void)MakeOcrEngine("nosuch"), core::ConfigError);
    EXPECT_THROW((void)ParseLayout("column"), core::ConfigError);
    EXPECT_EQ(ParseLayout("word"), Layout::kWord);
}

/// A shell script engine in `dir` printing `json` to {out} (or doing `body` instead).
std::string ScriptEngine(const testing::TempDir& dir, const std::string& name,
                         const std::string& body) {
    const std::string path = dir.File(name);
    testing::WriteBytes(path, "#!/bin/sh\n" + body + "\n");
    return "'cmd:sh " + path + " {in} {out}'";
}

TEST(CommandEngine, ReadsTheJsonItsProgramWrites) {
    testing::TempDir dir;
    const std::string image = dir.File("page.png"), out = dir.File("out.json");
    testing::WriteBytes(image, "the engine does not look");
    const std::string ok = ScriptEngine(
        dir, "ok.sh",
        "printf '%s' '{\"engine\": \"fake\", \"version\": \"1.2\", \"lines\": [{\"text\": "
        "\"HELLO 42\", \"box\": [1, 2, 30, 8], \"confidence\": 0.97}, {\"text\": \"low\", "
        "\"box\": [0, 0, 1, 1], \"confidence\": 0.2}]}' > \"$2\"");
    ASSERT_EQ(RunUtto("ocr --image " + image + " --engine " + ok + " --out " + out), 0);
    const std::string doc = ReadText(out);
    EXPECT_NE(doc.find("\"HELLO 42\""), std::string::npos) << doc;
    EXPECT_EQ(doc.find("\"low\""), std::string::npos) << doc;  // below --min-confidence 0.95
    EXPECT_NE(doc.find("\"version\": \"1.2\""), std::string::npos) << doc;
    EXPECT_NE(doc.find("\"lines_below_min_confidence\": 1"), std::string::npos) << doc;
}

TEST(CommandEngine, BadOutputTimeoutsAndFailuresExit2AndWriteNothing) {
    testing::TempDir dir;
    const std::string image = dir.File("page.png"), out = dir.File("out.json");
    testing::WriteBytes(image, "x");
    const std::vector<std::string> bad = {
        ScriptEngine(dir, "junk.sh", "printf 'not json' > \"$2\""),
        ScriptEngine(dir, "nolines.sh", "printf '{}' > \"$2\""),
        ScriptEngine(dir, "conf.sh",
                     "printf '%s' '{\"lines\": [{\"text\": \"a\", \"box\": [0, 0, 1, 1], "
                     "\"confidence\": 1.5}]}' > \"$2\""),
        ScriptEngine(dir, "box.sh",
                     "printf '%s' '{\"lines\": [{\"text\": \"a\", \"box\": [0, 0], "
                     "\"confidence\": 1}]}' > \"$2\""),
        ScriptEngine(dir, "silent.sh", "exit 0"),
        ScriptEngine(dir, "fails.sh", "exit 3"),
    };
    for (const std::string& engine : bad) {
        EXPECT_EQ(RunUtto("ocr --image " + image + " --engine " + engine + " --out " + out), 2)
            << engine;
        EXPECT_FALSE(std::filesystem::exists(out)) << engine;
    }
    const std::string slow = ScriptEngine(dir, "slow.sh", "sleep 5");
    EXPECT_EQ(RunUtto("ocr --image " + image + " --engine " + slow +
                      " --engine-timeout 0.3 --out " + out),
              2);
    EXPECT_FALSE(std::filesystem::exists(out));
    EXPECT_THROW((void)MakeOcrEngine("cmd:engine {in}"), core::ConfigError);  // no {out}
    OcrOptions no_time;
    no_time.timeout_s = 0.0;
    EXPECT_THROW((void)MakeOcrEngine("cmd:e {in} {out}", no_time), core::ConfigError);
}

TEST(ParseOcrJson, NamesTheFieldAtFault) {
    try {
        (void)ParseOcrJson(
            nlohmann::json::parse(R"({"lines": [{"text": "a", "box": [0, 0, 1, 1]}]})"),
            "engine x");
        FAIL() << "accepted a line without confidence";
    } catch (const core::Error& e) {
        EXPECT_NE(std::string(e.what()).find("lines[0].confidence"), std::string::npos) << e.what();
    }
}

TEST(OcrCommand, WritesLinesWithTheEngineAndItsVersion) {
    UTTO_REQUIRE_DATA("ocr/tesseract/phototest.tif");
    testing::TempDir dir;
    const std::string out = dir.File("out.json");
    ASSERT_EQ(RunUtto("ocr --image " + testing::DataDir() + "/ocr/tesseract/phototest.tif " +
                      "--min-confidence 0 --out " + out),
              0);
    const std::string doc = ReadText(out);
    EXPECT_NE(doc.find("\"engine\": \"tesseract\""), std::string::npos);
    EXPECT_NE(doc.find("\"lines\""), std::string::npos);
    EXPECT_NE(doc.find("\"confidence\""), std::string::npos);
    EXPECT_NE(doc.find("\"version\""), std::string::npos);
}

}  // namespace
}  // namespace utto::ocr

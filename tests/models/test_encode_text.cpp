#include <gtest/gtest.h>

#include <filesystem>

#include "../common/temp_dir.hpp"
#include "utto/core/error.hpp"
#include "utto/io/npy.hpp"
#include "utto/io/provenance.hpp"
#include "utto/pipelines/encode_text.hpp"

namespace utto::pipelines {
namespace {

TEST(EncodeText, WritesClassByTemplateByDimAndARunRecord) {
    testing::TempDir dir;
    EncodeTextConfig c;
    c.classes = "sofa, couch ,shower curtain";
    c.templates = "clip7";
    c.out = dir.File("t.npy");
    const EncodeTextSummary s = RunEncodeText(c);
    std::vector<int64_t> shape;
    const std::vector<float> data = io::ReadNpyAsFloat(c.out, &shape);
    EXPECT_EQ(shape, (std::vector<int64_t>{3, 7, 256}));
    EXPECT_EQ(std::vector<float>(data.begin(), data.begin() + 7 * 256),
              std::vector<float>(data.begin() + 7 * 256, data.begin() + 14 * 256));  // couch = sofa
    const nlohmann::json record = io::ReadJson(s.record_path);
    EXPECT_EQ(record["classes"][2], "shower curtain");
    EXPECT_EQ(record["setting"], "private");
    EXPECT_EQ(record["output"]["shape"][1], 7);
}

TEST(EncodeText, BadInputWritesNothing) {
    testing::TempDir dir;
    EncodeTextConfig c;
    c.classes = "sofa,,chair";
    c.out = dir.File("t.npy");
    EXPECT_THROW((void)RunEncodeText(c), core::ConfigError);
    c.classes = "sofa";
    c.templates = dir.File("missing.txt");
    EXPECT_THROW((void)RunEncodeText(c), core::ConfigError);
    c.templates = "single";
    c.text_encoder = "table:" + dir.File("missing.npy");
    EXPECT_THROW((void)RunEncodeText(c), core::FileError);
    // A missing class-list file is an error naming it, not a class called like the path.
    c.text_encoder = "builtin";
    for (const std::string& missing : {dir.File("classes.txt"), std::string("lists/my_classes")}) {
        c.classes = missing;
        try {
            (void)RunEncodeText(c);
            ADD_FAILURE() << missing << " was taken as a class name";
        } catch (const core::FileError& e) {
            EXPECT_NE(std::string(e.what()).find(missing), std::string::npos) << e.what();
        }
    }
    EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
}

}  // namespace
}  // namespace utto::pipelines

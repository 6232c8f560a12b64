#include <gtest/gtest.h>

#include <fstream>

#include "../common/data_dir.hpp"
#include "../common/temp_dir.hpp"
#include "utto/core/error.hpp"
#include "utto/models/prompt_templates.hpp"
#include "utto/models/text_encoder.hpp"

namespace utto::models {
namespace {

TEST(PromptTemplates, EightyMatchTheSharedList) {
    UTTO_REQUIRE_DATA("clip/imagenet_templates_80.txt");
    const std::vector<std::string> from_file =
        ReadTemplateFile(testing::DataDir() + "/clip/imagenet_templates_80.txt");
    EXPECT_EQ(from_file, ClipImageNetTemplates());
    EXPECT_EQ(ClipImageNetTemplates().size(), 80u);
}

TEST(PromptTemplates, SevenAreASubsetOfTheEighty) {
    ASSERT_EQ(ClipSevenTemplates().size(), 7u);
    for (const std::string& t : ClipSevenTemplates()) {
        EXPECT_NE(std::find(ClipImageNetTemplates().begin(), ClipImageNetTemplates().end(), t),
                  ClipImageNetTemplates().end())
            << t;
    }
    EXPECT_EQ(ResolveTemplates("single"), (std::vector<std::string>{"a {} in a scene"}));
    EXPECT_EQ(FillTemplate("a {} in a scene", "sofa"), "a sofa in a scene");
}

TEST(PromptTemplates, FileErrors) {
    testing::TempDir dir;
    testing::WriteBytes(dir.File("t.txt"), "# comment\na {}.\n\nthe {}\n");
    EXPECT_EQ(ResolveTemplates(dir.File("t.txt")), (std::vector<std::string>{"a {}.", "the {}"}));
    testing::WriteBytes(dir.File("bad.txt"), "a {}.\nno placeholder\n");
    try {
        (void)ReadTemplateFile(dir.File("bad.txt"));
        FAIL();
    } catch (const core::FileError& e) {
        EXPECT_NE(std::string(e.what()).find("line 2"), std::string::npos) << e.what();
    }
    EXPECT_THROW((void)ResolveTemplates("clip81"), core::ConfigError);
    EXPECT_THROW((void)FillTemplate("{} and {}", "x"), core::ConfigError);
}

}  // namespace
}  // namespace utto::models

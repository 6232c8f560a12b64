#include <gtest/gtest.h>

#include "utto/core/error.hpp"
#include "utto/io/class_list.hpp"

namespace utto::io {
namespace {

TEST(ClassList, NamesWithAndWithoutIds) {
    const ClassList a = ParseClassList("wall\nfloor\n\n# comment\nshower curtain\n", "a.txt");
    EXPECT_EQ(a.names, (std::vector<std::string>{"wall", "floor", "shower curtain"}));
    EXPECT_EQ(a.ids, (std::vector<int>{0, 1, 2}));
    const ClassList b = ParseClassList("wall\t1\r\nfloor\t2\r\nshower curtain\t28\r\n", "b.txt");
    EXPECT_EQ(b.ids, (std::vector<int>{1, 2, 28}));
    EXPECT_EQ(b.names[2], "shower curtain");
}

TEST(ClassList, Errors) {
    EXPECT_THROW(ParseClassList("", "e.txt"), core::FileError);
    EXPECT_THROW(ParseClassList("\n# only a comment\n", "e.txt"), core::FileError);
    EXPECT_THROW(ParseClassList("wall\t1\nfloor\n", "e.txt"), core::FileError);
    EXPECT_THROW(ParseClassList("wall\tone\n", "e.txt"), core::FileError);
    EXPECT_THROW(ParseClassList("wall\nwall\n", "e.txt"), core::FileError);
    EXPECT_THROW(ParseClassList("wall\t1\nfloor\t1\n", "e.txt"), core::FileError);
    try {
        ParseClassList("", "empty.txt");
    } catch (const core::FileError& e) {
        EXPECT_NE(std::string(e.what()).find("empty.txt"), std::string::npos);
        EXPECT_NE(std::string(e.what()).find("empty"), std::string::npos);
    }
}

}  // namespace
}  // namespace utto::io

// Base64 against the test vectors of RFC 4648 section 10.
#include <gtest/gtest.h>

#include "utto/view/base64.hpp"

namespace utto::view {
namespace {

TEST(Base64, Rfc4648Vectors) {
    const std::pair<std::string, std::string> cases[] = {{"", ""},
                                                         {"f", "Zg=="},
                                                         {"fo", "Zm8="},
                                                         {"foo", "Zm9v"},
                                                         {"foob", "Zm9vYg=="},
                                                         {"fooba", "Zm9vYmE="},
                                                         {"foobar", "Zm9vYmFy"}};
    for (const auto& [in, want] : cases) {
        std::string out = "x";
        AppendBase64(in.data(), in.size(), out);
        EXPECT_EQ(out, "x" + want) << in;
    }
    const unsigned char high[] = {0xff, 0xfe, 0xfd};
    std::string out;
    AppendBase64(high, 3, out);
    EXPECT_EQ(out, "//79");
}

}  // namespace
}  // namespace utto::view

// UTF-8 validation of user text.
#include <gtest/gtest.h>

#include <string>

#include "bifctl/limits/utf8.hpp"

namespace bifctl {
namespace {

TEST(Utf8, AcceptsWellFormedText) {
  for (const char* text : {"", "hp115", "alpha=15deg", "\xC3\xA9t\xC3\xA9",     // été
                           "\xE2\x82\xAC", "\xF0\x9F\x9B\xA9", "\xEF\xBF\xBF",  // €, plane, U+FFFF
                           "\xF4\x8F\xBF\xBF", "a long ASCII run of more than eight bytes"}) {
    EXPECT_TRUE(IsValidUtf8(text)) << text;
    EXPECT_EQ(EscapeInvalidUtf8(text), text);
  }
}

TEST(Utf8, FindsTheFirstByteThatIsNot) {
  EXPECT_EQ(FindInvalidUtf8("model\xFF.toml"), 5u);
  EXPECT_EQ(FindInvalidUtf8("abcdefghij\x80"), 10u);   // a lone continuation byte
  EXPECT_EQ(FindInvalidUtf8("\xC0\xAF"), 0u);          // overlong '/'
  EXPECT_EQ(FindInvalidUtf8("\xE0\x80\xAF"), 0u);      // overlong, three bytes
  EXPECT_EQ(FindInvalidUtf8("x\xED\xA0\x80"), 1u);     // a surrogate
  EXPECT_EQ(FindInvalidUtf8("\xF4\x90\x80\x80"), 0u);  // above U+10FFFF
  EXPECT_EQ(FindInvalidUtf8("\xF5\x80\x80\x80"), 0u);
  EXPECT_EQ(FindInvalidUtf8("ok \xC3"), 3u);  // cut short
  EXPECT_EQ(FindInvalidUtf8("\xE2\x82"), 0u);
  EXPECT_EQ(FindInvalidUtf8("\xC3\xA9\xE9t\xE9"), 2u);               // Latin-1 after UTF-8
  EXPECT_EQ(FindInvalidUtf8(std::string("a\0b", 3)), std::nullopt);  // NUL is UTF-8
}

TEST(Utf8, EscapesOnlyTheBadBytes) {
  EXPECT_EQ(EscapeInvalidUtf8("caf\xE9.toml"), "caf\\xE9.toml");
  EXPECT_EQ(EscapeInvalidUtf8("\xC3\xA9\xFF\xFE"), "\xC3\xA9\\xFF\\xFE");
  EXPECT_TRUE(IsValidUtf8(EscapeInvalidUtf8("\x80\x81\xC0\xAF\xED\xA0\x80")));
}

}  // namespace
}  // namespace bifctl

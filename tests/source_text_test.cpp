// Source positions and excerpts: columns in characters, the caret under its
// character through tabs and string escapes, windows of long lines.
#include "bifctl/model/source_text.hpp"

#include <gtest/gtest.h>

#include <string>

namespace bifctl {
namespace {

TEST(SourceText, Utf8SequencesAreValidatedStrictly) {
  EXPECT_EQ(Utf8SequenceLength("a", 0), 1u);
  EXPECT_EQ(Utf8SequenceLength("\xce\xb9", 0), 2u);          // iota
  EXPECT_EQ(Utf8SequenceLength("\xe2\x82\xac", 0), 3u);      // euro sign
  EXPECT_EQ(Utf8SequenceLength("\xf0\x9f\x98\x80", 0), 4u);  // emoji
  EXPECT_EQ(Utf8SequenceLength("\xce", 0), 0u);              // truncated
  EXPECT_EQ(Utf8SequenceLength("\xc0\xaf", 0), 0u);          // overlong '/'
  EXPECT_EQ(Utf8SequenceLength("\xed\xa0\x80", 0), 0u);      // surrogate U+D800
  EXPECT_EQ(Utf8SequenceLength("\xf4\x90\x80\x80", 0), 0u);  // above U+10FFFF
  EXPECT_EQ(Utf8SequenceLength("\xff", 0), 0u);
  EXPECT_EQ(Utf8SequenceLength("\x80", 0), 0u);  // a continuation byte alone
}

TEST(SourceText, ColumnsCountCharacters) {
  EXPECT_EQ(ColumnOfByte("abc", 2), 3);
  EXPECT_EQ(ColumnOfByte("\xce\xb9\xce\xb9x", 4), 3);  // two iotas, then x
  EXPECT_EQ(ColumnOfByte("\xffx", 1), 2);              // an invalid byte is one
}

TEST(SourceText, ExcerptKeepsTabsSoTheCaretStaysUnderItsCharacter) {
  EXPECT_EQ(Excerpt("x = \"y\"", 6), "x = \"y\"\n         ^");
  EXPECT_EQ(Excerpt("\tx = 1", 2, 1), "\tx = 1\n    \t^");
  EXPECT_EQ(Excerpt("ab", 1, 2), "ab\n    ^~");
  // Under a character after a non-ASCII one: one space per character.
  EXPECT_EQ(Excerpt("\xce\xb9 = q", 5), "\xce\xb9 = q\n        ^");
  // Control characters and invalid bytes are shown as '?'.
  EXPECT_EQ(Excerpt("a\x01\xff", 3), "a??\n      ^");
}

TEST(SourceText, LongLinesAreShownAsAWindowAroundTheColumn) {
  std::string line(10000, 'a');
  line[5000] = 'X';
  const std::string excerpt = Excerpt(line, 5001, 3);
  const size_t newline = excerpt.find('\n');
  const std::string shown = excerpt.substr(0, newline);
  const std::string caret = excerpt.substr(newline + 1);
  EXPECT_EQ(shown.size(), 3u + 120u + 3u);  // "..." + window + "..."
  EXPECT_EQ(shown.substr(0, 3), "...");
  EXPECT_EQ(shown.substr(shown.size() - 3), "...");
  const size_t at = caret.find('^') - 4;  // the caret line is indented by 4
  EXPECT_EQ(shown[at], 'X');
  EXPECT_EQ(caret.substr(caret.find('^')), "^~~");
  // A short line is shown whole; the start of a long line has no "..." before.
  EXPECT_EQ(Excerpt(std::string(100, 'b'), 50).substr(0, 100), std::string(100, 'b'));
  EXPECT_EQ(Excerpt(line, 3).substr(0, 3), "aaa");
}

TEST(SourceText, AbbreviateCutsAtACharacter) {
  EXPECT_EQ(Abbreviate("short"), "short");
  EXPECT_EQ(Abbreviate(std::string(100, 'z'), 10), "zzzzzzzzzz...");
  EXPECT_EQ(Abbreviate("\xce\xb9\xce\xb9\xce\xb9", 2), "\xce\xb9\xce\xb9...");
}

// Column of decoded byte `offset` of the string value starting at column 5
// of line 1 ("x = " before it).
int ColumnInString(const std::string& value_source, size_t offset) {
  const SourceText source("x = " + value_source + "\n");
  return source.InString(1, 5, offset).column;
}

TEST(SourceText, PositionsInsideStringsFollowEscapes) {
  // "ab": a at column 6.
  EXPECT_EQ(ColumnInString("\"ab\"", 0), 6);
  EXPECT_EQ(ColumnInString("\"ab\"", 1), 7);
  // \t \" \\ \n take two columns for one byte of the value.
  EXPECT_EQ(ColumnInString(R"("\t\"\\\nq")", 4), 14);
  // \u00e9 is 6 columns for the 2 bytes of e-acute; \U0001F600 10 for 4.
  EXPECT_EQ(ColumnInString(R"("\u00e9q")", 2), 12);
  EXPECT_EQ(ColumnInString(R"("\U0001F600q")", 4), 16);
  // A raw non-ASCII character is one column for its bytes.
  EXPECT_EQ(ColumnInString("\"\xce\xb9q\"", 2), 7);
  // Literal strings have no escapes.
  EXPECT_EQ(ColumnInString(R"('\tq')", 2), 8);
  // The end of the value is the closing quote.
  EXPECT_EQ(ColumnInString("\"ab\"", 2), 8);
}

TEST(SourceText, PositionsInsideMultiLineStrings) {
  const SourceText source(
      "x = \"\"\"\n  a +\n  b\"\"\"\ny = '''c\nd'''\nz = \"\"\"e \\\n   f\"\"\"\n");
  // The newline after """ is not part of the value: byte 0 is line 2.
  auto at = source.InString(1, 5, 0);
  EXPECT_EQ(at.line, 2);
  EXPECT_EQ(at.column, 1);
  at = source.InString(1, 5, 8);  // "  a +\n  b": b is byte 8
  EXPECT_EQ(at.line, 3);
  EXPECT_EQ(at.column, 3);
  at = source.InString(4, 5, 2);  // '''c\nd''': d is byte 2
  EXPECT_EQ(at.line, 5);
  EXPECT_EQ(at.column, 1);
  at = source.InString(6, 5, 2);  // "e \<newline>   f": the backslash trims, f is byte 2
  EXPECT_EQ(at.line, 7);
  EXPECT_EQ(at.column, 4);
}

TEST(SourceText, LinesWithoutTheirBreaks) {
  const SourceText source("a\r\nbb\n\nccc");
  EXPECT_EQ(source.line_count(), 4);
  EXPECT_EQ(source.Line(1), "a");
  EXPECT_EQ(source.Line(2), "bb");
  EXPECT_EQ(source.Line(3), "");
  EXPECT_EQ(source.Line(4), "ccc");
  EXPECT_EQ(source.Line(5), "");
  EXPECT_EQ(source.ExcerptAt(9, 1), "");
}

}  // namespace
}  // namespace bifctl

// The scan before toml++: what it refuses (with the place) and what it lets
// through to toml++.
#include "bifctl/model/toml_guard.hpp"

#include <gtest/gtest.h>

#include <string>

#include "bifctl/model/errors.hpp"
#include "bifctl/model/input_limits.hpp"

namespace bifctl {
namespace {

// The message of the error for `text`, or "" when the scan accepts it.
std::string ErrorOf(const std::string& text) {
  try {
    CheckTomlText(SourceText(text), "t.toml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(TomlGuard, AcceptsWhatTomlAllows) {
  EXPECT_EQ(ErrorOf("a = \"\xce\xb9\" # \xce\xb9 in a comment\n"), "");
  EXPECT_EQ(ErrorOf("\"\xce\xb9\" = 1\n"), "");  // a quoted key
  EXPECT_EQ(ErrorOf("\xef\xbb\xbf"
                    "a = 1\n"),
            "");                                                      // a byte-order mark
  EXPECT_EQ(ErrorOf("a = \"\"\"\n[[[{{{ \"\n\xce\xb9\"\"\"\n"), "");  // brackets in a string
  EXPECT_EQ(ErrorOf("a = '''x''''\n"), "");  // a quote before the closing '''
  std::string parts = "k";
  for (int i = 1; i < kMaxTomlKeyParts; ++i) parts += " . \"k\"";
  EXPECT_EQ(ErrorOf(parts + " = 1\n"), "");
  EXPECT_EQ(ErrorOf("a = " + std::string(kMaxTomlNesting, '[') + std::string(kMaxTomlNesting, ']') +
                    "\n"),
            "");
  EXPECT_EQ(ErrorOf("x = 1.5e3\ny = 1979-05-27T07:32:00.5\n"), "");
}

TEST(TomlGuard, RefusesNonAsciiOutsideStringsAndComments) {
  // The two bytes of iota as a bare key: toml++ 3.3.0 would reach an
  // unreachable branch of its Unicode tables.
  EXPECT_NE(ErrorOf("\xce\xb9 = 1\n")
                .find("t.toml:1:1: error: character '\xce\xb9' outside a "
                      "string or comment"),
            std::string::npos);
  EXPECT_NE(ErrorOf("a = 1\nb = [1,\xc2\xa0 2]\n").find("t.toml:2:8:"), std::string::npos);
}

TEST(TomlGuard, AQuoteInsideABareValueOpensNoString) {
  // toml++ reads 0)"s0... as one value token and looks at the iota after
  // the quote as outside a string (its unreachable branch): found by
  // fuzzing.
  EXPECT_NE(ErrorOf("Z= 0)\"s0\xce\xb9)\"sU")
                .find("t.toml:1:9: error: character '\xce\xb9' "
                      "outside a string or comment"),
            std::string::npos);
  EXPECT_NE(ErrorOf("a = 1.\"\xce\xb9\"\n").find("t.toml:1:8:"), std::string::npos);
  // Nor does a bracket inside one: toml++ reads -!_""_"['... up to a value
  // terminator (found by fuzzing: the scan had taken the quote after the
  // '[' for a string).
  EXPECT_NE(ErrorOf("l= [-!_\"\"_\"['\xef\xbb\xbb_\"'")
                .find("t.toml:1:14: error: character '\xef\xbb\xbb' outside a string or comment"),
            std::string::npos);
  EXPECT_NE(ErrorOf("a = 1{'\xce\xb9'}\n").find("t.toml:1:8:"), std::string::npos);
  // A terminator ends the token: strings after it are strings.
  EXPECT_EQ(ErrorOf("a = [1,'\xce\xb9', 2 ,\"\xce\xb9\"]\nb = {c = 1, d = '\xce\xb9'}\n"), "");
  // Quotes that open strings: values, array items, quoted and dotted keys.
  EXPECT_EQ(
      ErrorOf(
          "a = \"\xce\xb9\"\nb = [\"\xce\xb9\",'\xce\xb9']\nc.\"\xce\xb9\" = { \"\xce\xb9\" = 1 }\n"
          "[\"\xce\xb9\".'\xce\xb9']\n[[ d . \"\xce\xb9\" ]]\n"),
      "");
}

TEST(TomlGuard, RefusesInvalidUtf8Anywhere) {
  EXPECT_NE(ErrorOf("a = 1 # \xff\n").find("t.toml:1:9: error: invalid UTF-8 (byte 0xFF)"),
            std::string::npos);
  EXPECT_NE(ErrorOf("a = \"x\xc3\"\n").find("t.toml:1:7: error: invalid UTF-8 (byte 0xC3)"),
            std::string::npos);
  EXPECT_NE(ErrorOf("a = '''\n\xed\xa0\x80'''\n").find("t.toml:2:1:"), std::string::npos);
}

TEST(TomlGuard, RefusesDeepKeysAndNesting) {
  std::string key = "a";
  for (int i = 0; i < 300000; ++i) key += ".a";
  EXPECT_NE(ErrorOf(key + " = 1\n").find("t.toml:1:65: error: a dotted key has more than 32 parts"),
            std::string::npos);
  EXPECT_NE(ErrorOf("[" + key.substr(0, 101) + "]\n").find("t.toml:1:66:"), std::string::npos);
  EXPECT_NE(ErrorOf("a = " + std::string(1000, '{'))
                .find("t.toml:1:37: error: arrays and inline "
                      "tables nest deeper than 32 levels"),
            std::string::npos);
}

TEST(TomlGuard, RefusesStringsTheLineEnds) {
  EXPECT_NE(ErrorOf("a = \"abc\nb = 1\n")
                .find("t.toml:1:5: error: the string is not closed on "
                      "its line"),
            std::string::npos);
  EXPECT_NE(ErrorOf("a = \"abc\\\"\n").find("t.toml:1:5:"), std::string::npos);  // \" escaped
  EXPECT_NE(ErrorOf("a = 'abc\n").find("t.toml:1:5: error: the literal string is not closed"),
            std::string::npos);
  EXPECT_NE(ErrorOf("a = \"\"\"abc\n")
                .find("t.toml:1:5: error: the multi-line string is never "
                      "closed"),
            std::string::npos);
}

TEST(TomlGuard, RefusesTableHeadersWithoutAName) {
  // toml++ 3.3.0 asserts that a header's name starts with a key character
  // or a quote (and assumes it in a release build): found by fuzzing.
  EXPECT_NE(ErrorOf("a = 1\n[=\n")
                .find("t.toml:2:2: error: a table header needs a name ([name] "
                      "or [[name]]), not '='"),
            std::string::npos);
  EXPECT_NE(ErrorOf("  [[ .a]]\n").find("t.toml:1:6:"), std::string::npos);
  EXPECT_NE(ErrorOf("[").find("t.toml:1:2:"), std::string::npos);
  // An array that starts a line inside an array is no header.
  EXPECT_EQ(ErrorOf("a = [\n  [1, 2],\n]\n"), "");
  EXPECT_EQ(ErrorOf("[ 'quoted' ]\n[[\"b\".c]]\n"), "");
}

TEST(TomlGuard, RefusesBracketsThatCloseTheWrongKind) {
  // toml++ 3.3.0 asserts on a '}' where an array expects a value: found by
  // fuzzing ("a=[}").
  EXPECT_NE(ErrorOf("a=[}").find("t.toml:1:4: error: '}' where the '[' of line 1, column 3 needs "
                                 "its ']'"),
            std::string::npos);
  EXPECT_NE(ErrorOf("a = {b = [1,\n}]}").find("t.toml:2:1:"), std::string::npos);
  EXPECT_EQ(ErrorOf("a = [{b = [1]}, {c = {d = 2}}]\n[t]\n[[u]]\n"), "");
}

TEST(TomlGuard, RefusesADateFollowedByOneDigit) {
  // toml++ 3.3.0 asserts after reading "1979-05-27 1" as the start of a
  // date-time: found by fuzzing.
  for (const char* text :
       {"x=1979-05-27 1\n", "x = [1979-05-27 1]", "x = {a = 0000-00-00 0}", "x = 1979-05-27 1"}) {
    EXPECT_NE(ErrorOf(text).find("is neither a date nor a date-time"), std::string::npos) << text;
  }
  EXPECT_NE(ErrorOf("x=1979-05-27 1\n").find("t.toml:1:3:"), std::string::npos);
  // toml++'s test is looser than a date: ten characters besides
  // underscores, '-' the fifth and the eighth (found by fuzzing).
  for (const char* text : {"x=1979-05-2x 1\n", "x = 1_979-05-27 1\n", "x = [1979-05-2x 1, 2]"}) {
    EXPECT_NE(ErrorOf(text).find("is neither a date nor a date-time"), std::string::npos) << text;
  }
  // Not ten such characters, or no single digit after the space: toml++
  // reports these itself.
  for (const char* text : {"x = 1979-05-2xy 1\n", "x = 1979-05-2x 12\n", "x = 1979-05 1\n"})
    EXPECT_EQ(ErrorOf(text).find("is neither a date nor a date-time"), std::string::npos) << text;
  EXPECT_EQ(ErrorOf("x = 1979-05-27 07:32:00\ny = 1979-05-27\nz = 1979-05-27 # 1\n"), "");
  EXPECT_EQ(ErrorOf("1979-05-27 = 1\n"), "");  // a key is not a value
}

TEST(TomlGuard, DatesAndTimesFollowTheGrammarOfToml) {
  // toml++ 3.3.0 asserts in parse_time on this one (found by fuzzing).
  EXPECT_NE(ErrorOf("Z=1979-05-27taneQ:9-")
                .find("t.toml:1:3: error: '1979-05-27taneQ:9-' is "
                      "neither a date nor a time"),
            std::string::npos);
  for (const char* text : {"a = 1979-05-27T07:32\n", "a = 07:32\n", "a = 1979-5-27\n",
                           "a = 1979-05-27T07:32:00+7:00\n", "a = 1979-05-27 07:32:00.\n",
                           "a = 07:32:00Z\n", "a = [12:00:00x]\n", "a = 1979-05-27x\n"})
    EXPECT_NE(ErrorOf(text).find("is neither a date nor a time"), std::string::npos) << text;
  // Every form TOML 1.0 has.
  EXPECT_EQ(ErrorOf("a = 1979-05-27T07:32:00Z\nb = 1979-05-27T00:32:00-07:00\n"
                    "c = 1979-05-27T00:32:00.999999+07:00\nd = 1979-05-27 07:32:00\n"
                    "e = 1979-05-27t07:32:00z\nf = 1979-05-27T07:32:00\ng = 1979-05-27\n"
                    "h = 07:32:00\ni = 00:32:00.999999\nj = [1979-05-27, 07:32:00]\n"
                    "k = {l = 1979-05-27 07:32:00} # 12:00\nm = -1e-5\nn = 1_000\n"),
            "");
}

TEST(TomlGuard, RefusesNonAsciiWhereTomlppAsksIfItIsWhitespace) {
  // After a backslash in a multi-line basic string toml++ 3.3.0 asks whether
  // the next character is whitespace (its unreachable branch for many
  // non-ASCII characters): found by fuzzing ("""\<U+FCFF>""").
  const std::string iota = "\xce\xb9";
  EXPECT_NE(ErrorOf(R"(a = """\)"
                    "\xef\xb3\xbf"
                    R"(""")")
                .find("t.toml:1:9: error: '\\\xef\xb3\xbf' is not an escape sequence"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"(a = "\)" + iota + "\"")
                .find("t.toml:1:7: error: '\\" + iota + "' is not an escape sequence"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"(a = """x \)"
                    "\n   " +
                    iota + R"(""")")
                .find("t.toml:2:4: error: '" + iota +
                      "' right after a line-ending backslash cannot be read; write it as an "
                      "escape (\\u03B9)"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"(a = """x \  )" + iota + R"(""")").find("t.toml:1:13:"), std::string::npos);
  // Non-ASCII anywhere else in strings is fine.
  EXPECT_EQ(ErrorOf(R"(a = """)" + iota +
                    R"( \)"
                    "\n  x" +
                    iota +
                    R"(\n""")"
                    "\nb = '''\\" +
                    iota + "'''\n"),
            "");
}

TEST(TomlGuard, RefusesBigFilesAndLines) {
  EXPECT_NE(ErrorOf(std::string(kMaxInputFileBytes + 1, '#'))
                .find("t.toml: error: the file is "
                      "larger than 4 MiB"),
            std::string::npos);
  const std::string long_line = "# " + std::string(kMaxLineBytes, 'c') + "\n";
  EXPECT_NE(ErrorOf("a = 1\n" + long_line)
                .find("t.toml:2:1048577: error: line 2 is 1048578 "
                      "bytes long"),
            std::string::npos);
}

}  // namespace
}  // namespace bifctl

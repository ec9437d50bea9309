#include "bifctl/model/toml_guard.hpp"

#include <fmt/format.h>

#include <string_view>
#include <vector>

#include "bifctl/model/errors.hpp"
#include "bifctl/model/input_limits.hpp"

namespace bifctl {

namespace {

// toml++'s is_value_terminator, for ASCII (the scan refuses the rest
// outside strings).
bool IsValueTerminator(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == ']' || c == '}' || c == ',' ||
         c == '#';
}

// The first character of a value that toml++ reads as one bare token
// (anything but a string, an array, an inline table or a terminator).
bool StartsValueToken(char c) {
  return static_cast<unsigned char>(c) > 0x20 && static_cast<unsigned char>(c) < 0x7F &&
         !IsValueTerminator(c) && c != '"' && c != '\'' && c != '[' && c != '{' && c != '=';
}

bool IsBareKeyCharacter(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' ||
         c == '-';
}

class Scanner {
 public:
  Scanner(const SourceText& source, const std::string& file)
      : source_(source), text_(source.text()), file_(file) {}

  void Run() {
    if (text_.size() > kMaxInputFileBytes) {
      throw InputError({file_, 0, 0}, fmt::format("the file is larger than {} MiB, the limit on "
                                                  "input files",
                                                  kMaxInputFileBytes >> 20));
    }
    for (int line = 1; line <= source_.line_count(); ++line) {
      if (source_.Line(line).size() > kMaxLineBytes) {
        Fail(source_.LineStart(line) + kMaxLineBytes,
             fmt::format("line {} is {} bytes long, longer than the limit of {} MiB", line,
                         source_.Line(line).size(), kMaxLineBytes >> 20));
      }
    }
    size_t i = text_.compare(0, 3, "\xEF\xBB\xBF") == 0 ? 3 : 0;  // a byte-order mark
    while (i < text_.size()) {
      const char c = text_[i];
      if (c == '\n') {
        line_start_ = true;
        if (open_.empty()) in_key_ = true;
      } else if (c != ' ' && c != '\t' && c != '\r' && c != '#') {
        // The first character of a statement decides whether it is a header.
        if (!(c == '[' && line_start_)) line_start_ = false;
      }
      if (c == '=') in_key_ = false;
      if (in_value_) {
        // Inside a bare value token (a number, date, boolean or garbage)
        // toml++ reads every character up to a value terminator as part of
        // it: quotes and brackets there open nothing, and a non-ASCII
        // character is one it asks whether it is whitespace (found by
        // fuzzing: 'l= [-!_""_"['\u{FEFB}' reached the unreachable branch).
        if (IsValueTerminator(c)) {
          in_value_ = false;
        } else {
          if (static_cast<unsigned char>(c) >= 0x80) NonAscii(i);
          ++i;
          continue;
        }
      }
      if (!in_key_ && StartsValueToken(c)) {
        DateThenDigit(i);
        DateOrTime(i);
        in_value_ = true;
        ++i;
        continue;
      }
      if (c == '#') {
        i = Comment(i);
      } else if ((c == '"' || c == '\'') && OpensString(i)) {
        const bool multi = text_.compare(i, 3, std::string(3, c)) == 0;
        const size_t end = multi ? MultiLineString(i) : String(i);
        EndPart(multi);
        if (!multi) StartPart(i);
        i = end;
        EndPart(false);
        continue;
      } else if (static_cast<unsigned char>(c) >= 0x80) {
        NonAscii(i);
      } else if (IsBareKeyCharacter(c)) {
        if (!in_part_) StartPart(i);
        in_part_ = true;
        ++i;
      } else if (c == '.') {
        if (parts_ > 0 && !after_dot_) {
          after_dot_ = true;
        } else {
          parts_ = 0;
        }
        in_part_ = false;
        ++i;
      } else if (c == ' ' || c == '\t') {
        in_part_ = false;
        ++i;
      } else {
        parts_ = 0;
        after_dot_ = in_part_ = false;
        const bool header = c == '[' && open_.empty() && line_start_;
        if (header) TableHeader(i);
        if (c == '[' || c == '{') {
          // A header and an inline table hold keys, an array values.
          in_key_ = header || c == '{' ||
                    (c == '[' && !open_.empty() && in_key_ && text_[open_.back()] == '[');
          open_.push_back(i);
          if (static_cast<int>(open_.size()) > kMaxTomlNesting) {
            Fail(i, fmt::format("arrays and inline tables nest deeper than {} levels",
                                kMaxTomlNesting));
          }
        } else if ((c == ']' || c == '}') && !open_.empty()) {
          // toml++ 3.3.0 asserts that a '}' does not stand where an array
          // expects a value (found by fuzzing): a bracket must close its
          // own kind.
          const size_t opened = open_.back();
          const char expected = text_[opened] == '[' ? ']' : '}';
          if (c != expected) {
            const int line = LineOf(opened);
            Fail(i, fmt::format("'{}' where the '{}' of line {}, column {} needs its '{}'", c,
                                text_[opened], line,
                                ColumnOfByte(source_.Line(line), opened - source_.LineStart(line)),
                                expected));
          }
          open_.pop_back();
          in_key_ = false;  // what follows a value or a header is no key
        } else if (c == ',') {
          in_key_ = !open_.empty() && text_[open_.back()] == '{';
        }
        ++i;
      }
    }
  }

 private:
  [[noreturn]] void Fail(size_t offset, const std::string& message) const {
    const int line = LineOf(offset);
    const int column = ColumnOfByte(source_.Line(line), offset - source_.LineStart(line));
    throw InputError({file_, line, column}, message, source_.ExcerptAt(line, column));
  }
  int LineOf(size_t offset) const {
    int lo = 1, hi = source_.line_count();
    while (lo < hi) {
      const int mid = (lo + hi + 1) / 2;
      if (source_.LineStart(mid) <= offset) {
        lo = mid;
      } else {
        hi = mid - 1;
      }
    }
    return lo;
  }

  // Whether the quote at byte i opens a string as toml++ reads it: at the
  // start of a key or value (after whitespace, '=', '[', '{', ',' or a line
  // break), or after the dot of a dotted key. Inside a bare value token
  // (1"x", 1."x") toml++ reads the quote as part of the token and looks at
  // the characters after it as it does outside strings, so they are checked
  // as such here (found by fuzzing: 'Z= 0)"s0\u03b9)"' reached the
  // unreachable branch).
  bool OpensString(size_t i) const {
    if (i == 0 || (i == 3 && text_.compare(0, 3, "\xEF\xBB\xBF") == 0)) return true;
    const char before = text_[i - 1];
    if (before == '.') return in_key_;
    return before == ' ' || before == '\t' || before == '\n' || before == '\r' || before == '=' ||
           before == '[' || before == '{' || before == ',';
  }

  // A value that starts at byte i with a date, a space and one digit
  // ("1979-05-27 1"): toml++ 3.3.0 takes the space for the separator of a
  // date-time and asserts that a character follows the digit (found by
  // fuzzing). Its test is looser than a date: a token that starts with a
  // digit and has ten characters besides underscores, '-' the fifth and the
  // eighth ("1979-05-2x", "1_979-05-27" too, found by fuzzing). Any such
  // token followed by a space and one digit is invalid TOML, so all of them
  // are refused.
  void DateThenDigit(size_t i) const {
    if (i >= text_.size() || text_[i] < '0' || text_[i] > '9') return;
    const std::string_view terminators = " \t\r\n,]}#";
    std::string chars;
    size_t k = i;
    for (; k < text_.size() && terminators.find(text_[k]) == std::string_view::npos; ++k) {
      if (text_[k] != '_') chars += text_[k];
      if (chars.size() > 10) return;
    }
    if (chars.size() != 10 || chars[4] != '-' || chars[7] != '-') return;
    if (k + 1 >= text_.size() || text_[k] != ' ' || text_[k + 1] < '0' || text_[k + 1] > '9')
      return;
    // At the end of the text toml++ reads no further, but the value is just
    // as invalid.
    if (k + 2 < text_.size() && terminators.find(text_[k + 2]) == std::string_view::npos) return;
    Fail(i, fmt::format("'{}' is neither a date nor a date-time (a time is HH:MM:SS, as in "
                        "1979-05-27 07:32:00)",
                        text_.substr(i, k + 2 - i)));
  }

  // A value token at byte i that toml++ reads as a date or a time (four
  // digits and a '-', or a ':' in it) must be one, in the grammar of TOML
  // 1.0: toml++ 3.3.0 asserts on malformed ones ("1979-05-27taneQ:9-" in
  // parse_time, found by fuzzing). Valid dates and times pass unchanged.
  void DateOrTime(size_t i) const {
    const std::string_view terminators = " \t\r\n,]}#";
    auto token_end = [&](size_t from) {
      size_t k = from;
      while (k < text_.size() && terminators.find(text_[k]) == std::string_view::npos) ++k;
      return k;
    };
    const size_t end = token_end(i);
    const std::string_view token(text_.data() + i, end - i);
    auto digits = [](std::string_view t, size_t at, size_t n) {
      if (at + n > t.size()) return false;
      for (size_t k = at; k < at + n; ++k)
        if (t[k] < '0' || t[k] > '9') return false;
      return true;
    };
    // HH:MM:SS[.frac][offset] from `at` to the end of `t`.
    auto time = [&](std::string_view t, size_t at, bool offset_allowed) {
      if (!digits(t, at, 2) || t.size() < at + 8 || t[at + 2] != ':' || !digits(t, at + 3, 2) ||
          t[at + 5] != ':' || !digits(t, at + 6, 2))
        return false;
      size_t k = at + 8;
      if (k < t.size() && t[k] == '.') {
        const size_t first = ++k;
        while (k < t.size() && t[k] >= '0' && t[k] <= '9') ++k;
        if (k == first) return false;
      }
      if (k == t.size()) return true;
      if (!offset_allowed) return false;
      if ((t[k] == 'Z' || t[k] == 'z') && k + 1 == t.size()) return true;
      return (t[k] == '+' || t[k] == '-') && t.size() == k + 6 && digits(t, k + 1, 2) &&
             t[k + 3] == ':' && digits(t, k + 4, 2);
    };
    const bool date_like = digits(token, 0, 4) && token.size() > 4 && token[4] == '-';
    if (!date_like && token.find(':') == std::string_view::npos) return;
    bool valid;
    size_t shown_end = end;
    if (!date_like) {
      valid = time(token, 0, false);  // a local time
    } else if (token.size() < 10 || !digits(token, 5, 2) || token[7] != '-' ||
               !digits(token, 8, 2)) {
      valid = false;
    } else if (token.size() == 10) {
      // A date, or a date-time with a space before its time.
      valid = true;
      if (end + 1 < text_.size() && text_[end] == ' ' && text_[end + 1] >= '0' &&
          text_[end + 1] <= '9') {
        shown_end = token_end(end + 1);
        valid = time(std::string_view(text_.data() + end + 1, shown_end - end - 1), 0, true);
      }
    } else {
      valid = (token[10] == 'T' || token[10] == 't') && time(token, 11, true);
    }
    if (!valid)
      Fail(i, fmt::format("'{}' is neither a date nor a time (TOML writes 1979-05-27, "
                          "07:32:00, 1979-05-27T07:32:00.999-07:00)",
                          text_.substr(i, std::min<size_t>(shown_end - i, 40))));
  }

  // A table header [name] or [[name]] opens at byte i (at the start of a
  // statement): its name must start with a key character or a quote
  // (toml++ 3.3.0 asserts that it does, and assumes it in a release build).
  void TableHeader(size_t i) {
    size_t k = i + 1;
    if (k < text_.size() && text_[k] == '[') ++k;
    while (k < text_.size() && (text_[k] == ' ' || text_[k] == '\t')) ++k;
    // A non-ASCII character is reported as such by the scan that follows.
    if (k < text_.size() && (IsBareKeyCharacter(text_[k]) || text_[k] == '"' || text_[k] == '\'' ||
                             static_cast<unsigned char>(text_[k]) >= 0x80)) {
      line_start_ = false;
      return;
    }
    Fail(k,
         k < text_.size() && text_[k] != '\n' && text_[k] != '\r'
             ? fmt::format("a table header needs a name ([name] or [[name]]), not '{}'", text_[k])
             : std::string("a table header needs a name ([name] or [[name]])"));
  }

  // A key part (bare or quoted) starts at byte i: it continues a dotted key
  // right after a dot, and starts a new one otherwise.
  void StartPart(size_t i) {
    parts_ = after_dot_ ? parts_ + 1 : 1;
    after_dot_ = false;
    if (parts_ > kMaxTomlKeyParts) {
      Fail(i, fmt::format("a dotted key has more than {} parts", kMaxTomlKeyParts));
    }
  }
  void EndPart(bool reset) {
    in_part_ = false;
    if (reset) parts_ = 0, after_dot_ = false;
  }

  [[noreturn]] void NonAscii(size_t i) const {
    const size_t n = Utf8SequenceLength(text_, i);
    if (n == 0) InvalidUtf8(i);
    Fail(i, fmt::format("character '{}' outside a string or comment: TOML keys without quotes are "
                        "ASCII letters, digits, '_' and '-' (quote the key)",
                        text_.substr(i, n)));
  }
  [[noreturn]] void InvalidUtf8(size_t i) const {
    Fail(i, fmt::format("invalid UTF-8 (byte 0x{:02X}); the file must be UTF-8",
                        static_cast<unsigned char>(text_[i])));
  }
  // Past a character inside a string or comment, checking its encoding.
  size_t Character(size_t i) const {
    const size_t n = Utf8SequenceLength(text_, i);
    if (n == 0) InvalidUtf8(i);
    return i + n;
  }

  size_t Comment(size_t i) const {
    while (i < text_.size() && text_[i] != '\n') i = Character(i);
    return i;
  }
  // A single-line string from its opening quote to past its closing quote.
  // One that the line ends first is refused here: toml++ would call the
  // line break an "unescaped control character".
  size_t String(size_t i) const {
    const size_t open = i;
    const char quote = text_[i++];
    while (i < text_.size() && text_[i] != '\n' && text_[i] != '\r') {
      if (text_[i] == quote) return i + 1;
      if (quote == '"' && text_[i] == '\\' && i + 1 < text_.size() && text_[i + 1] != '\n' &&
          text_[i + 1] != '\r') {
        EscapedAscii(i + 1);
        i = Character(i + 1);
        continue;
      }
      i = Character(i);
    }
    Fail(open, quote == '"'
                   ? "the string is not closed on its line (a string in \" ends with an "
                     "unescaped \"; a string of several lines is written in \"\"\")"
                   : "the literal string is not closed on its line (a string in ' ends with '; "
                     "a string of several lines is written in ''')");
  }
  size_t MultiLineString(size_t i) const {
    const size_t start = i;
    const char quote = text_[i];
    const std::string delimiter(3, quote);
    i += 3;
    while (i < text_.size()) {
      if (text_.compare(i, 3, delimiter) == 0) {
        i += 3;
        // Up to two more quotes belong to the value.
        for (int k = 0; k < 2 && i < text_.size() && text_[i] == quote; ++k) ++i;
        return i;
      }
      if (quote == '"' && text_[i] == '\\' && i + 1 < text_.size()) {
        i = AfterBackslash(i + 1);
        continue;
      }
      i = Character(i);
    }
    Fail(start, fmt::format("the multi-line string is never closed (it ends with {})", delimiter));
  }

  // An escape names an ASCII character (b t n f r " \ u U); after a
  // backslash toml++ 3.3.0 asks whether a non-ASCII character is whitespace,
  // which for U+00A1..U+0499 and other ranges is its unreachable branch.
  void EscapedAscii(size_t i) const {
    if (static_cast<unsigned char>(text_[i]) < 0x80) return;
    const size_t n = Utf8SequenceLength(text_, i);
    if (n == 0) InvalidUtf8(i);
    Fail(i, fmt::format("'\\{}' is not an escape sequence (\\b \\t \\n \\f \\r \\\" \\\\ \\uXXXX "
                        "\\UXXXXXXXX)",
                        text_.substr(i, n)));
  }
  // Past what follows a backslash (at byte i - 1) of a multi-line basic
  // string: an escape, or a line-ending backslash and the whitespace and
  // line breaks it removes. toml++ 3.3.0 asks whether the first character
  // after those is whitespace, so it must not be a non-ASCII one (found by
  // fuzzing: """\<U+FCFF>""").
  size_t AfterBackslash(size_t i) const {
    auto space = [&](size_t k) { return text_[k] == ' ' || text_[k] == '\t'; };
    auto line_break = [&](size_t k) { return text_[k] == '\n' || text_[k] == '\r'; };
    if (!space(i) && !line_break(i)) {
      EscapedAscii(i);
      return Character(i);
    }
    size_t k = i;
    while (k < text_.size() && (space(k) || line_break(k))) ++k;
    if (k < text_.size() && static_cast<unsigned char>(text_[k]) >= 0x80) {
      const size_t n = Utf8SequenceLength(text_, k);
      if (n == 0) InvalidUtf8(k);
      Fail(k, fmt::format("'{}' right after a line-ending backslash cannot be read; write it as "
                          "an escape (\\u{:04X})",
                          text_.substr(k, n), static_cast<uint32_t>(DecodeAt(k, n))));
    }
    return k;
  }
  char32_t DecodeAt(size_t i, size_t n) const {
    const auto byte = [&](size_t k) { return static_cast<unsigned char>(text_[i + k]); };
    if (n == 2) return (byte(0) & 0x1Fu) << 6 | (byte(1) & 0x3Fu);
    if (n == 3) return (byte(0) & 0x0Fu) << 12 | (byte(1) & 0x3Fu) << 6 | (byte(2) & 0x3Fu);
    return (byte(0) & 0x07u) << 18 | (byte(1) & 0x3Fu) << 12 | (byte(2) & 0x3Fu) << 6 |
           (byte(3) & 0x3Fu);
  }

  const SourceText& source_;
  const std::string& text_;
  const std::string& file_;
  std::vector<size_t> open_;  // the open [ and { (offsets), innermost last
  int parts_ = 0;
  bool after_dot_ = false;
  bool in_part_ = false;
  bool line_start_ = true;  // only whitespace (or nothing) since the line began
  bool in_key_ = true;      // where a key is read (not a value)
  bool in_value_ = false;   // inside a bare value token
};

}  // namespace

void CheckTomlText(const SourceText& source, const std::string& file) {
  Scanner(source, file).Run();
}

}  // namespace bifctl

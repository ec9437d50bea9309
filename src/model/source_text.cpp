#include "bifctl/model/source_text.hpp"

#include <algorithm>

namespace bifctl {

namespace {

constexpr int kWholeLineUpTo = 160;  // characters shown without a window
constexpr int kWindow = 120;         // characters of a window
constexpr int kBeforeColumn = 60;    // of which before the column

// Index of the character after the one at byte i.
size_t NextCharacter(std::string_view s, size_t i) {
  return i + std::max<size_t>(Utf8SequenceLength(s, i), 1);
}

char32_t CodePoint(std::string_view s, size_t i, size_t length) {
  const auto byte = [&](size_t k) { return static_cast<unsigned char>(s[i + k]); };
  switch (length) {
    case 1:
      return byte(0);
    case 2:
      return (byte(0) & 0x1Fu) << 6 | (byte(1) & 0x3Fu);
    case 3:
      return (byte(0) & 0x0Fu) << 12 | (byte(1) & 0x3Fu) << 6 | (byte(2) & 0x3Fu);
    default:
      return (byte(0) & 0x07u) << 18 | (byte(1) & 0x3Fu) << 12 | (byte(2) & 0x3Fu) << 6 |
             (byte(3) & 0x3Fu);
  }
}

// Characters a message must not show as they are: controls (a terminal
// would act on them) and the bidirectional overrides (they reorder what
// the reader sees).
bool Unprintable(char32_t c) {
  return c < 0x20 || (c >= 0x7F && c <= 0x9F) || c == 0x200E || c == 0x200F ||
         (c >= 0x202A && c <= 0x202E) || (c >= 0x2066 && c <= 0x2069);
}

size_t Utf8Length(char32_t c) { return c < 0x80 ? 1 : c < 0x800 ? 2 : c < 0x10000 ? 3 : 4; }

}  // namespace

size_t Utf8SequenceLength(std::string_view s, size_t i) {
  if (i >= s.size()) return 0;
  const auto b0 = static_cast<unsigned char>(s[i]);
  if (b0 < 0x80) return 1;
  size_t n = 0;
  char32_t minimum = 0;
  if ((b0 & 0xE0) == 0xC0) {
    n = 2, minimum = 0x80;
  } else if ((b0 & 0xF0) == 0xE0) {
    n = 3, minimum = 0x800;
  } else if ((b0 & 0xF8) == 0xF0) {
    n = 4, minimum = 0x10000;
  } else {
    return 0;
  }
  if (i + n > s.size()) return 0;
  for (size_t k = 1; k < n; ++k) {
    if ((static_cast<unsigned char>(s[i + k]) & 0xC0) != 0x80) return 0;
  }
  const char32_t c = CodePoint(s, i, n);
  if (c < minimum || c > 0x10FFFF || (c >= 0xD800 && c <= 0xDFFF)) return 0;
  return n;
}

int ColumnOfByte(std::string_view line, size_t offset) {
  offset = std::min(offset, line.size());
  int column = 1;
  for (size_t i = 0; i < offset; i = NextCharacter(line, i)) ++column;
  return column;
}

std::string Excerpt(std::string_view line, int column, int length) {
  int count = 0;
  for (size_t i = 0; i < line.size(); i = NextCharacter(line, i)) ++count;
  const int at = std::clamp(column - 1, 0, count);
  int first = 0, last = count;
  if (count > kWholeLineUpTo) {
    first = std::max(0, at - kBeforeColumn);
    last = std::min(count, first + kWindow);
    first = std::max(0, last - kWindow);
  }
  std::string shown = first > 0 ? "..." : "";
  std::string caret = first > 0 ? "   " : "";
  int k = 0;
  for (size_t i = 0; i < line.size() && k < last; i = NextCharacter(line, i), ++k) {
    if (k < first) continue;
    const size_t n = Utf8SequenceLength(line, i);
    const bool tab = line[i] == '\t';
    if (tab) {
      shown += '\t';
    } else if (n == 0 || Unprintable(CodePoint(line, i, n))) {
      shown += '?';
    } else {
      shown.append(line.substr(i, n));
    }
    if (k < at) caret += tab ? '\t' : ' ';
  }
  if (last < count) shown += "...";
  caret += '^';
  const int tildes = std::min(length - 1, std::max(0, last - at - 1));
  if (tildes > 0) caret.append(static_cast<size_t>(tildes), '~');
  return shown + "\n    " + caret;
}

std::string Abbreviate(std::string_view text, size_t max_characters) {
  size_t i = 0, count = 0;
  while (i < text.size() && count < max_characters) i = NextCharacter(text, i), ++count;
  if (i >= text.size()) return std::string(text);
  return std::string(text.substr(0, i)) + "...";
}

SourceText::SourceText(std::string text) : text_(std::move(text)) {
  line_start_.push_back(0);
  for (size_t i = 0; i < text_.size(); ++i) {
    if (text_[i] == '\n') line_start_.push_back(i + 1);
  }
}

std::string_view SourceText::Line(int line) const {
  if (line <= 0 || line > line_count()) return {};
  const size_t begin = line_start_[line - 1];
  size_t end = line < line_count() ? line_start_[line] - 1 : text_.size();
  if (end > begin && text_[end - 1] == '\r') --end;
  return std::string_view(text_).substr(begin, end - begin);
}

std::string SourceText::ExcerptAt(int line, int column, int length) const {
  if (line <= 0 || line > line_count()) return "";
  return Excerpt(Line(line), column, length);
}

SourceText::Position SourceText::InString(int line, int column, size_t offset) const {
  const Position start{line, column};
  if (line <= 0 || line > line_count() || column <= 0) return start;
  const std::string_view text(text_);
  const std::string_view first = Line(line);
  size_t p = 0;
  for (int c = 1; c < column && p < first.size(); ++c) p = NextCharacter(first, p);
  p += LineStart(line);
  if (p >= text.size() || (text[p] != '"' && text[p] != '\'')) return start;
  const char quote = text[p];
  const bool basic = quote == '"';
  const bool multi = text.compare(p, 3, std::string(3, quote)) == 0;
  size_t q = p + (multi ? 3 : 1);
  // A newline right after the opening """ or ''' is not part of the value.
  if (multi && text.compare(q, 2, "\r\n") == 0) {
    q += 2;
  } else if (multi && q < text.size() && text[q] == '\n') {
    ++q;
  }
  auto position_of = [&](size_t byte) {
    const auto it = std::upper_bound(line_start_.begin(), line_start_.end(), byte);
    const int l = static_cast<int>(it - line_start_.begin());
    return Position{l, ColumnOfByte(Line(l), byte - LineStart(l))};
  };
  auto is_space = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; };
  size_t decoded = 0;
  while (q < text.size()) {
    const char c = text[q];
    if (!multi && (c == quote || c == '\n')) break;
    if (multi && c == quote) {
      // Up to two quotes may stand right before the closing delimiter.
      size_t run = 0;
      while (q + run < text.size() && text[q + run] == quote) ++run;
      if (run >= 3 && run <= 5) {
        if (run == 3 || offset >= decoded + (run - 3)) {
          return position_of(q + std::min(offset - decoded, run - 3));
        }
      }
    }
    size_t source = 1, value = 1;
    if (basic && c == '\\' && q + 1 < text.size()) {
      const char e = text[q + 1];
      if (e == 'u' || e == 'U') {
        source = e == 'u' ? 6 : 10;
        char32_t code = 0;
        for (size_t k = q + 2; k < std::min(q + source, text.size()); ++k) {
          const char h = text[k];
          const int digit = h >= '0' && h <= '9'   ? h - '0'
                            : h >= 'a' && h <= 'f' ? h - 'a' + 10
                            : h >= 'A' && h <= 'F' ? h - 'A' + 10
                                                   : 0;
          code = code * 16 + static_cast<char32_t>(digit);
        }
        value = Utf8Length(code);
      } else if (multi && is_space(e)) {
        // A line-ending backslash: the whitespace and newlines after it
        // are not part of the value.
        source = 1;
        while (q + source < text.size() && is_space(text[q + source])) ++source;
        value = 0;
      } else {
        source = 2;
      }
    } else if (c == '\r' && q + 1 < text.size() && text[q + 1] == '\n') {
      source = 2;
    } else {
      source = std::max<size_t>(Utf8SequenceLength(text, q), 1);
      value = source;
    }
    if (value > 0 && offset < decoded + value) return position_of(q);
    decoded += value;
    q += source;
  }
  return position_of(std::min(q, text.size()));
}

}  // namespace bifctl

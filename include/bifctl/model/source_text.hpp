// The text of an input file as its messages show it: lines, columns counted
// in characters (UTF-8 code points, as toml++ counts them), the offending
// line with a caret under the error (a window of a long line), and the
// source position of a character of a TOML string value (through escapes,
// literal and multi-line strings).
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace bifctl {

// Length of the UTF-8 sequence that starts at text[i] (1 to 4), or 0 when
// the bytes there are not valid UTF-8 (overlong forms, surrogates and code
// points above U+10FFFF are invalid).
size_t Utf8SequenceLength(std::string_view text, size_t i);

// The 1-based column of byte `offset` of `line` (characters before it + 1;
// an invalid byte counts as one character).
int ColumnOfByte(std::string_view line, size_t offset);

// `line` and, under it, a caret at 1-based character column `column` with
// `length` - 1 tildes after it: "LINE\n    ^~~" (InputError indents the first
// line). Lines longer than 160 characters are shown as a window of 120
// characters around the column, cut ends marked "...". Control characters and
// invalid bytes are shown as '?'; tabs are kept, in the caret line too, so
// the caret stays under its character.
std::string Excerpt(std::string_view line, int column, int length = 1);

// `text` for a message: at most `max_characters` characters (cut at a
// character boundary, "..." added), so that a message stays one readable
// line whatever the input.
std::string Abbreviate(std::string_view text, size_t max_characters = 60);

class SourceText {
 public:
  explicit SourceText(std::string text);

  const std::string& text() const { return text_; }
  int line_count() const { return static_cast<int>(line_start_.size()); }
  // Line `line` (1-based) without its line break; empty when out of range.
  std::string_view Line(int line) const;
  // Byte offset of the start of line `line` (1-based).
  size_t LineStart(int line) const { return line_start_[line - 1]; }
  // The excerpt of line `line` (empty when out of range).
  std::string ExcerptAt(int line, int column, int length = 1) const;

  struct Position {
    int line;
    int column;
  };
  // Where byte `offset` of the value of the TOML string whose opening quote
  // is at (line, column) is in the source. An offset at (or past) the end of
  // the value gives the closing quote. When (line, column) is not the start
  // of a string, (line, column) itself.
  Position InString(int line, int column, size_t offset) const;

 private:
  std::string text_;
  std::vector<size_t> line_start_;
};

}  // namespace bifctl

// A check of a TOML text before toml++ 3.3.0 parses it, for the inputs that
// toml++ does not survive: 300,000 dotted key parts overflow its stack (it
// walks nested tables recursively), and a non-ASCII character outside a
// string or comment (where TOML 1.0 allows only ASCII: bare keys are
// A-Za-z0-9_-) reaches an unreachable branch of its Unicode tables (an
// error message for U+00A1..U+0499 is undefined behaviour). The check also
// bounds the file and line sizes and the nesting of arrays and inline
// tables (input_limits.hpp), and requires valid UTF-8 everywhere.
#pragma once

#include <string>

#include "bifctl/model/source_text.hpp"

namespace bifctl {

// Throws InputError with file, line, column and the offending line at the
// first problem; the text is left to toml++ otherwise.
void CheckTomlText(const SourceText& source, const std::string& file);

}  // namespace bifctl

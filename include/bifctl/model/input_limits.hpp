// Limits on the size and depth of what bifctl reads (model files, aircraft
// files, their CSV tables, expressions on the command line), so that no
// input can exhaust the stack or the memory: beyond a limit the input is
// refused with file, line, column and the offending text (exit code 2).
// Documented in docs/model-files.md ("Limits") and docs/aircraft-files.md.
#pragma once

#include <cstddef>

namespace bifctl {

// A model file, an aircraft file or a CSV table: 4 MiB. The largest real
// files are a few hundred KB (a 20,000-term generated sum is 0.5 MB); the
// worst 4 MiB file (every byte a TOML value or an expression node) costs
// under 0.5 GB while it is read.
inline constexpr size_t kMaxInputFileBytes = size_t{4} << 20;

// A JSON result read back to start a run from one of its points (--start
// FILE:LABEL): 64 MiB. With every orbit kept, 500 orbits of a 13-state
// aircraft on 50 x 4 nodes take about 40 MB; the parsed document takes
// about as much memory again.
inline constexpr size_t kMaxSavedRunBytes = size_t{64} << 20;

// One line of a TOML file: 1 MiB.
inline constexpr size_t kMaxLineBytes = size_t{1} << 20;

// The text of one expression: 1 MiB (a 20,000-term sum of products of named
// coefficients and symbols is about 0.5 MB).
inline constexpr size_t kMaxExpressionBytes = size_t{1} << 20;

// Nesting of one expression: parentheses, function calls, unary signs and
// the operands of ^ each open a level; at most 256 levels. Flat sums and
// products of any length nest one level only. Hand-written models nest
// fewer than 20; the parser and the walkers recurse once per level.
inline constexpr int kMaxExpressionDepth = 256;

// A TOML key or table header has at most 32 dotted parts, and arrays and
// inline tables nest at most 32 deep: toml++ 3.3.0 walks nested tables
// recursively, and 300,000 dotted parts overflow its stack.
inline constexpr int kMaxTomlKeyParts = 32;
inline constexpr int kMaxTomlNesting = 32;

}  // namespace bifctl

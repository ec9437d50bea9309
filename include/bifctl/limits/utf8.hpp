// UTF-8 validation of text a user gives (command-line arguments, names and
// cells of files read), where it enters: JSON, CSV and the HTML reports are
// UTF-8, and nlohmann::json refuses to write anything else.
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace bifctl {

// The offset of the first byte that does not begin a well-formed UTF-8
// sequence (RFC 3629: no overlong forms, no surrogates, nothing above
// U+10FFFF), or nullopt when all of `text` is valid.
std::optional<size_t> FindInvalidUtf8(std::string_view text);
inline bool IsValidUtf8(std::string_view text) { return !FindInvalidUtf8(text).has_value(); }

// `text` for a message: valid sequences as they are, every other byte as
// \xNN, so that the message itself is valid UTF-8.
std::string EscapeInvalidUtf8(std::string_view text);

}  // namespace bifctl

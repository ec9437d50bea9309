// Output files are written to a temporary file beside the target and renamed,
// so a reader never sees a half-written file and a failed run leaves none.
#pragma once

#include <string>

namespace bifctl {

// Throws InputError when the file cannot be written.
void WriteFileAtomically(const std::string& path, const std::string& content);

}  // namespace bifctl

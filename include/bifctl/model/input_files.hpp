// The files this process has read (model files, their tables, CSV inputs),
// recorded where they are opened, so that no output of the run can replace
// one of them (io/output_files.hpp). In the lowest layer so that every
// module that reads a file can record it.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace bifctl {

struct InputFile {
  std::string path;  // absolute, normalised, symbolic links resolved
  // Device and inode when the file existed when it was recorded.
  bool has_identity = false;
  uint64_t device = 0;
  uint64_t inode = 0;
};

// Records `path` as an input of this run (thread-safe; a path recorded twice
// is kept once). Paths a command will read later may be recorded up front.
void RecordInputFile(const std::string& path);

// Every input recorded so far, in the order first recorded.
std::vector<InputFile> RecordedInputFiles();

}  // namespace bifctl

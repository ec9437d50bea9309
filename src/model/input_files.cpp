#include "bifctl/model/input_files.hpp"

#include <sys/stat.h>

#include <filesystem>
#include <mutex>

namespace bifctl {
namespace {

std::mutex& RegistryMutex() {
  static std::mutex mutex;
  return mutex;
}

std::vector<InputFile>& Registry() {
  static std::vector<InputFile> files;
  return files;
}

}  // namespace

void RecordInputFile(const std::string& path) {
  if (path.empty()) return;
  namespace fs = std::filesystem;
  InputFile file;
  std::error_code ec;
  fs::path absolute = fs::absolute(path, ec);
  if (ec) absolute = path;
  const fs::path normal = fs::weakly_canonical(absolute, ec);
  file.path = (ec ? absolute.lexically_normal() : normal).string();
  struct stat st;
  if (::stat(path.c_str(), &st) == 0) {
    file.has_identity = true;
    file.device = static_cast<uint64_t>(st.st_dev);
    file.inode = static_cast<uint64_t>(st.st_ino);
  }
  std::lock_guard<std::mutex> lock(RegistryMutex());
  for (const InputFile& known : Registry()) {
    if (known.path == file.path && known.has_identity == file.has_identity &&
        known.device == file.device && known.inode == file.inode)
      return;
  }
  Registry().push_back(std::move(file));
}

std::vector<InputFile> RecordedInputFiles() {
  std::lock_guard<std::mutex> lock(RegistryMutex());
  return Registry();
}

}  // namespace bifctl

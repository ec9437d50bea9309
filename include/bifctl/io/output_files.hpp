// The output files of one run: each path is validated when it is named
// (before anything is computed), the contents are staged as they are
// computed, and Commit writes them all together at the end, all or none.
//
// What a path names decides how it is written:
//  * a regular file, or a name that does not exist yet, is replaced
//    atomically: the content goes to a temporary file in the same directory
//    (".bifctl-tmp.<pid>.<n>", short whatever the target's name), written and
//    fsynced, then renamed over the target. An existing file keeps its mode
//    (and its owner and group where the process may set them); a new file
//    gets 0666 less the umask.
//  * a character device, a FIFO or a symbolic link is written through:
//    opened (following the link), truncated where that means anything, and
//    written; never replaced.
//  * "-", or a path that names the process's standard output (/dev/stdout,
//    /proc/self/fd/1, the file stdout is redirected to), goes to standard
//    output (file descriptor 1), never truncated or replaced.
//
// Bad output paths are refused with InputError (exit code 2): an empty path,
// a directory, a missing or unwritable parent directory, a name longer than
// NAME_MAX or a path longer than PATH_MAX, a dangling symbolic link, a block
// device or socket, a file the run reads (model/input_files.hpp), the same
// file as another output, two outputs on standard output. /dev/null is
// exempt from the last two: any number of outputs may be discarded.
//
// Commit, with every target directory locked (flock, in device/inode order,
// so that concurrent runs writing the same files cannot interleave and
// cannot deadlock): stale temporaries of dead processes are removed, every
// regular output's temporary is written and fsynced, then the write-through
// targets are written (streams cannot be rolled back), then every temporary
// is renamed over its target (with the termination signals blocked) and the
// directories fsynced. A failure before the renames removes every temporary:
// no regular output changes. SIGINT, SIGTERM, SIGHUP, SIGQUIT and SIGPIPE
// during the commit remove the temporaries, then end the process by the same
// signal; a temporary left by SIGKILL is removed by the next run that writes
// into its directory.
#pragma once

#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

namespace bifctl {

enum class OutputTarget {
  kReplace,         // a regular file (or a new one): replaced atomically
  kWriteThrough,    // a character device, FIFO or symbolic link
  kStandardOutput,  // "-" or the process's standard output
};
std::string ToString(OutputTarget target);

class OutputFiles {
 public:
  // `standard_output` is where "-" goes: std::cout is written through file
  // descriptor 1 (after flushing it), any other stream as a stream.
  explicit OutputFiles(std::ostream& standard_output);
  ~OutputFiles();
  OutputFiles(const OutputFiles&) = delete;
  OutputFiles& operator=(const OutputFiles&) = delete;

  // Registers `path`, given to `option` (such as "--json"), and validates it
  // at once: InputError naming the option, the path and what is wrong.
  // With `create_directories`, missing parent directories are allowed and
  // created by Commit (and removed again when the commit fails).
  void Add(const std::string& path, const std::string& option, bool create_directories = false);

  // The content of an added path (as given to Add), once per Add.
  void Stage(const std::string& path, std::string content);

  // Writes every output; each must have been staged (std::logic_error
  // otherwise). Validates the paths again first (the computation may have
  // taken long). InputError when an output cannot be written, with no
  // regular output changed. Once per object.
  void Commit();

  // Whether an output goes to standard output (the readable summary then
  // goes to stderr).
  bool WritesToStandardOutput() const;
  // How `path` (as given to Add) will be written.
  OutputTarget TargetOf(const std::string& path) const;
  bool empty() const { return outputs_.empty(); }

  struct Output;  // defined in output_files.cpp

 private:
  Output& Find(const std::string& path);
  const Output& Find(const std::string& path) const;
  void CheckAgainstInputsAndOthers(const Output& output, size_t index) const;

  std::ostream* standard_output_;
  std::vector<Output> outputs_;
  bool committed_ = false;
};

}  // namespace bifctl

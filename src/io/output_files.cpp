#include "bifctl/io/output_files.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <fmt/format.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <climits>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <stdexcept>
#include <tuple>

#include "bifctl/model/errors.hpp"
#include "bifctl/model/input_files.hpp"

namespace bifctl {

struct OutputFiles::Output {
  std::string path;  // as given
  std::string option;
  bool create_directories = false;
  std::optional<std::string> content;
  // What the path names (Classify).
  OutputTarget target = OutputTarget::kReplace;
  bool exists = false;
  struct stat st = {};  // the file it names (links followed) when it exists; "-": stdout
  bool null_device = false;
  std::string canonical;  // absolute, symbolic links resolved where they exist; "-": empty
  std::string directory;  // kReplace: the directory that holds the file, as given
  std::string name;       // kReplace: the file's name in there
  std::vector<std::string> missing_directories;  // to create, outermost first
};

namespace {

namespace fs = std::filesystem;
using Output = OutputFiles::Output;

constexpr char kTemporaryPrefix[] = ".bifctl-tmp.";

std::string Errno(int e) { return std::strerror(e); }

bool SameFile(const struct stat& a, const struct stat& b) {
  return a.st_dev == b.st_dev && a.st_ino == b.st_ino;
}

// /dev/null discards: it may take any number of outputs and is never
// "standard output", even when stdout is redirected to it.
bool IsNullDevice(const struct stat& st) {
  return S_ISCHR(st.st_mode) && st.st_rdev == makedev(1, 3);
}

bool IsStandardOutput(const struct stat& st) {
  struct stat out;
  return !IsNullDevice(st) && ::fstat(STDOUT_FILENO, &out) == 0 && SameFile(st, out);
}

// As model/input_files.cpp records inputs, so that the two compare.
std::string Canonical(const fs::path& path) {
  std::error_code ec;
  fs::path absolute = fs::absolute(path, ec);
  if (ec) absolute = path;
  const fs::path normal = fs::weakly_canonical(absolute, ec);
  return (ec ? absolute.lexically_normal() : normal).string();
}

// Fills in what o->path names; InputError when it cannot be an output.
void Classify(Output* o) {
  const std::string& path = o->path;
  auto fail = [&](const std::string& why) {
    throw InputError(fmt::format("{} {}: {}", o->option, path, why));
  };
  o->exists = false;
  o->null_device = false;
  o->canonical.clear();
  o->directory.clear();
  o->name.clear();
  o->missing_directories.clear();
  if (path.empty()) {
    throw InputError(fmt::format(
        "{}: the path is empty (give a file name, or - for standard output)", o->option));
  }
  if (path == "-") {
    o->target = OutputTarget::kStandardOutput;
    o->exists = ::fstat(STDOUT_FILENO, &o->st) == 0;
    return;
  }
  const fs::path given(path);
  if (path.back() == '/') fail("names a directory (it ends with '/')");
  const std::string name = given.filename().string();
  if (name == "." || name == "..") fail("names a directory");
  std::error_code ec;
  const fs::path absolute = fs::absolute(given, ec);
  const size_t length = (ec ? given : absolute).lexically_normal().string().size();
  if (length >= PATH_MAX) {
    fail(
        fmt::format("the path is {} bytes long; the limit is {} (PATH_MAX)", length, PATH_MAX - 1));
  }
  const std::string directory = given.has_parent_path() ? given.parent_path().string() : ".";
  long name_max = NAME_MAX;  // of the directory's file system when it can be asked
  if (const long limit = ::pathconf(directory.c_str(), _PC_NAME_MAX); limit > 0) name_max = limit;
  if (static_cast<long>(name.size()) > name_max) {
    fail(fmt::format("the file name is {} bytes long; the limit is {} (NAME_MAX)", name.size(),
                     name_max));
  }
  o->canonical = Canonical(given);

  struct stat link;
  if (::lstat(path.c_str(), &link) != 0) {
    const int e = errno;
    if (e == ENOTDIR) fail(fmt::format("'{}' is not a directory", directory));
    if (e != ENOENT) fail(Errno(e));
    // A new file in `directory`.
    struct stat dir;
    if (::stat(directory.c_str(), &dir) == 0) {
      if (!S_ISDIR(dir.st_mode)) fail(fmt::format("'{}' is not a directory", directory));
      if (::access(directory.c_str(), W_OK | X_OK) != 0)
        fail(fmt::format("cannot create a file in '{}': {}", directory, Errno(errno)));
    } else if (errno == ENOENT && o->create_directories) {
      // Created by Commit: the nearest existing ancestor must take them.
      fs::path missing = directory;
      std::vector<std::string> chain;
      struct stat ancestor;
      for (;;) {
        chain.push_back(missing.string());
        missing = missing.has_parent_path() ? missing.parent_path() : fs::path(".");
        if (::stat(missing.c_str(), &ancestor) == 0) break;
        if (errno != ENOENT) fail(fmt::format("'{}': {}", missing.string(), Errno(errno)));
      }
      if (!S_ISDIR(ancestor.st_mode))
        fail(fmt::format("'{}' is not a directory", missing.string()));
      if (::access(missing.c_str(), W_OK | X_OK) != 0) {
        fail(fmt::format("cannot create the directory '{}' in '{}': {}", chain.back(),
                         missing.string(), Errno(errno)));
      }
      o->missing_directories.assign(chain.rbegin(), chain.rend());
    } else if (errno == ENOENT) {
      fail(fmt::format("the directory '{}' does not exist", directory));
    } else if (errno == ENOTDIR) {
      fail(fmt::format("'{}' is not a directory", directory));
    } else {
      fail(fmt::format("the directory '{}': {}", directory, Errno(errno)));
    }
    o->target = OutputTarget::kReplace;
    o->directory = directory;
    o->name = name;
    return;
  }

  struct stat st = link;
  if (S_ISLNK(link.st_mode)) {
    if (::stat(path.c_str(), &st) != 0) {
      const int e = errno;
      std::error_code link_ec;
      const std::string to = fs::read_symlink(given, link_ec).string();
      if (e == ENOENT) {
        fail(fmt::format(
            "is a symbolic link to '{}', which does not exist (outputs are never created "
            "through a symbolic link)",
            to));
      }
      fail(fmt::format("is a symbolic link that cannot be followed: {}", Errno(e)));
    }
    if (S_ISDIR(st.st_mode)) fail("is a symbolic link to a directory");
  }
  o->st = st;
  o->exists = true;
  o->null_device = IsNullDevice(st);
  if (S_ISDIR(st.st_mode)) fail("is a directory");
  if (S_ISBLK(st.st_mode) || S_ISSOCK(st.st_mode)) {
    fail(
        fmt::format("is a {}; outputs go to regular files, character devices, FIFOs or "
                    "standard output",
                    S_ISBLK(st.st_mode) ? "block device" : "socket"));
  }
  if (IsStandardOutput(st)) {
    o->target = OutputTarget::kStandardOutput;
    return;
  }
  if (S_ISREG(link.st_mode)) {
    if (::access(path.c_str(), W_OK) != 0) fail(fmt::format("cannot replace it: {}", Errno(errno)));
    if (::access(directory.c_str(), W_OK | X_OK) != 0) {
      fail(fmt::format("cannot replace it: the directory '{}' is not writable ({})", directory,
                       Errno(errno)));
    }
    o->target = OutputTarget::kReplace;
    o->directory = directory;
    o->name = name;
    return;
  }
  // A character device, a FIFO, or a symbolic link to one of those or to a
  // regular file.
  if (::access(path.c_str(), W_OK) != 0) fail(fmt::format("cannot write: {}", Errno(errno)));
  o->target = OutputTarget::kWriteThrough;
}

bool SameTarget(const Output& a, const Output& b) {
  if (a.null_device || b.null_device) return false;
  if (a.exists && b.exists && SameFile(a.st, b.st)) return true;
  return !a.canonical.empty() && a.canonical == b.canonical;
}

// Writes all of `data`; 0 or the errno of the failure.
int WriteAll(int fd, const std::string& data) {
  const char* p = data.data();
  size_t left = data.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, std::min<size_t>(left, size_t{1} << 30));
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return errno;
    if (n == 0) return EIO;
    p += n;
    left -= static_cast<size_t>(n);
  }
  return 0;
}

// --- Temporaries the signal handler removes. ------------------------------
// A fixed table (no allocation in the handler); an entry is published
// (directory >= 0) only once its name is complete, and published before the
// file is created, so that no moment leaves a temporary unregistered.

constexpr int kSlots = 64;
struct TemporarySlot {
  std::atomic<int> directory{-1};  // -1 free, -2 being filled in, else a directory fd
  char name[48] = {};
};
static_assert(std::atomic<int>::is_always_lock_free, "the signal handler needs lock-free atomics");
TemporarySlot g_slots[kSlots];

int Publish(int directory, const std::string& name) {
  if (name.size() >= sizeof(TemporarySlot::name)) throw std::logic_error("temporary name too long");
  for (int i = 0; i < kSlots; ++i) {
    int expected = -1;
    if (g_slots[i].directory.compare_exchange_strong(expected, -2)) {
      std::memcpy(g_slots[i].name, name.c_str(), name.size() + 1);
      g_slots[i].directory.store(directory, std::memory_order_release);
      return i;
    }
  }
  throw std::logic_error(fmt::format("more than {} temporary output files at once", kSlots));
}

void Unpublish(int slot) { g_slots[slot].directory.store(-1, std::memory_order_release); }

constexpr int kCleanupSignals[] = {SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGPIPE};
constexpr int kSignalCount = sizeof kCleanupSignals / sizeof kCleanupSignals[0];
struct sigaction g_previous[kSignalCount];
bool g_installed[kSignalCount];
struct sigaction g_previous_file_size;

// Async-signal-safe: unlinkat, sigaction, sigprocmask and raise only.
extern "C" void RemoveTemporariesAndReraise(int signal) {
  for (TemporarySlot& slot : g_slots) {
    const int directory = slot.directory.load(std::memory_order_acquire);
    if (directory >= 0) ::unlinkat(directory, slot.name, 0);
  }
  for (int i = 0; i < kSignalCount; ++i) {
    if (kCleanupSignals[i] == signal) ::sigaction(signal, &g_previous[i], nullptr);
  }
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, signal);
  ::sigprocmask(SIG_UNBLOCK, &set, nullptr);
  ::raise(signal);  // the default disposition ends the process by this signal
}

sigset_t CleanupSignalSet() {
  sigset_t set;
  sigemptyset(&set);
  for (int s : kCleanupSignals) sigaddset(&set, s);
  return set;
}

// While a commit runs: the termination signals remove the temporaries
// (those the process ignores stay ignored), and a file-size limit makes
// write() fail with EFBIG instead of killing the process with SIGXFSZ.
class SignalGuard {
 public:
  SignalGuard() {
    std::lock_guard<std::mutex> lock(Mutex());
    if (Users()++ > 0) return;
    struct sigaction action = {};
    action.sa_handler = RemoveTemporariesAndReraise;
    action.sa_mask = CleanupSignalSet();
    for (int i = 0; i < kSignalCount; ++i) {
      ::sigaction(kCleanupSignals[i], nullptr, &g_previous[i]);
      g_installed[i] = (g_previous[i].sa_flags & SA_SIGINFO) || g_previous[i].sa_handler != SIG_IGN;
      if (g_installed[i]) ::sigaction(kCleanupSignals[i], &action, nullptr);
    }
    struct sigaction ignore = {};
    ignore.sa_handler = SIG_IGN;
    ::sigaction(SIGXFSZ, &ignore, &g_previous_file_size);
  }
  ~SignalGuard() {
    std::lock_guard<std::mutex> lock(Mutex());
    if (--Users() > 0) return;
    for (int i = 0; i < kSignalCount; ++i) {
      if (g_installed[i]) ::sigaction(kCleanupSignals[i], &g_previous[i], nullptr);
    }
    ::sigaction(SIGXFSZ, &g_previous_file_size, nullptr);
  }
  SignalGuard(const SignalGuard&) = delete;
  SignalGuard& operator=(const SignalGuard&) = delete;

 private:
  static std::mutex& Mutex() {
    static std::mutex mutex;
    return mutex;
  }
  static int& Users() {
    static int users = 0;
    return users;
  }
};

// The renames run with the termination signals held back, so that a signal
// cannot leave some outputs renamed and the rest removed; one that arrives
// meanwhile is delivered after the last rename.
class SignalBlock {
 public:
  SignalBlock() {
    const sigset_t set = CleanupSignalSet();
    ::pthread_sigmask(SIG_BLOCK, &set, &previous_);
  }
  ~SignalBlock() { ::pthread_sigmask(SIG_SETMASK, &previous_, nullptr); }
  SignalBlock(const SignalBlock&) = delete;
  SignalBlock& operator=(const SignalBlock&) = delete;

 private:
  sigset_t previous_;
};

std::string NextTemporaryName() {
  static std::atomic<unsigned> counter{0};
  return fmt::format("{}{}.{}", kTemporaryPrefix, ::getpid(), counter++);
}

// Removes the temporaries of processes that no longer exist, owned by this
// user, from a directory this process has locked. Every writer holds the
// lock while its temporaries exist, so none of them is a live writer's
// (even one in another PID namespace).
void RemoveStaleTemporaries(int directory_fd) {
  const int fd = ::dup(directory_fd);
  if (fd < 0) return;
  DIR* dir = ::fdopendir(fd);
  if (dir == nullptr) {
    ::close(fd);
    return;
  }
  ::rewinddir(dir);
  const size_t prefix = std::strlen(kTemporaryPrefix);
  while (const dirent* entry = ::readdir(dir)) {
    const char* name = entry->d_name;
    if (std::strncmp(name, kTemporaryPrefix, prefix) != 0) continue;
    char* end = nullptr;
    const long pid = std::strtol(name + prefix, &end, 10);
    if (pid <= 0 || end == name + prefix || *end != '.' || pid == ::getpid()) continue;
    if (::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;  // alive
    struct stat st;
    if (::fstatat(directory_fd, name, &st, AT_SYMLINK_NOFOLLOW) != 0) continue;
    if (!S_ISREG(st.st_mode) || st.st_uid != ::geteuid()) continue;
    ::unlinkat(directory_fd, name, 0);
  }
  ::closedir(dir);
}

// The directories the regular outputs are renamed in, opened once each and
// locked in device/inode order.
class DirectoryLocks {
 public:
  ~DirectoryLocks() {
    for (const Entry& e : entries_) ::close(e.fd);
  }
  // The index of `directory` (opened now, the same for one directory named
  // twice).
  size_t Open(const Output& o) {
    const int fd = ::open(o.directory.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0) {
      throw InputError(fmt::format("{} {}: cannot open the directory '{}': {}", o.option, o.path,
                                   o.directory, Errno(errno)));
    }
    struct stat st;
    ::fstat(fd, &st);
    for (size_t i = 0; i < entries_.size(); ++i) {
      if (entries_[i].device == st.st_dev && entries_[i].inode == st.st_ino) {
        ::close(fd);
        return i;
      }
    }
    entries_.push_back({fd, st.st_dev, st.st_ino});
    return entries_.size() - 1;
  }
  void LockAll() {
    std::vector<const Entry*> order;
    for (const Entry& e : entries_) order.push_back(&e);
    std::sort(order.begin(), order.end(), [](const Entry* a, const Entry* b) {
      return std::tie(a->device, a->inode) < std::tie(b->device, b->inode);
    });
    // A file system without flock only loses the protection from
    // concurrent runs; the outputs are still written.
    for (const Entry* e : order) {
      while (::flock(e->fd, LOCK_EX) != 0 && errno == EINTR) {
      }
    }
  }
  int fd(size_t index) const { return entries_[index].fd; }
  size_t size() const { return entries_.size(); }

 private:
  struct Entry {
    int fd;
    dev_t device;
    ino_t inode;
  };
  std::vector<Entry> entries_;
};

// Directories Commit made for outputs (create_directories), removed again
// when the commit fails.
class CreatedDirectories {
 public:
  void Create(const Output& o) {
    for (const std::string& d : o.missing_directories) {
      if (::mkdir(d.c_str(), 0777) == 0) {
        made_.push_back(d);
      } else if (errno != EEXIST) {
        throw InputError(fmt::format("{} {}: cannot create the directory '{}': {}", o.option,
                                     o.path, d, Errno(errno)));
      }
    }
  }
  void RemoveAll() {
    for (auto d = made_.rbegin(); d != made_.rend(); ++d) ::rmdir(d->c_str());
    made_.clear();
  }

 private:
  std::vector<std::string> made_;
};

struct Temporary {
  size_t output;
  int directory_fd;
  std::string name;
  int slot;
  bool renamed = false;
};

std::string Describe(const Output& o) { return o.option + " " + o.path; }

std::string Join(const std::vector<std::string>& items) {
  std::string s;
  for (const auto& item : items) s += (s.empty() ? "" : ", ") + item;
  return s;
}

}  // namespace

std::string ToString(OutputTarget target) {
  switch (target) {
    case OutputTarget::kReplace:
      return "replace";
    case OutputTarget::kWriteThrough:
      return "write-through";
    case OutputTarget::kStandardOutput:
      return "standard-output";
  }
  return "unknown";
}

OutputFiles::OutputFiles(std::ostream& standard_output) : standard_output_(&standard_output) {}

OutputFiles::~OutputFiles() = default;

void OutputFiles::Add(const std::string& path, const std::string& option, bool create_directories) {
  if (committed_) throw std::logic_error("OutputFiles::Add after Commit");
  Output o;
  o.path = path;
  o.option = option;
  o.create_directories = create_directories;
  Classify(&o);
  CheckAgainstInputsAndOthers(o, outputs_.size());
  outputs_.push_back(std::move(o));
}

void OutputFiles::CheckAgainstInputsAndOthers(const Output& o, size_t index) const {
  for (size_t k = 0; k < index; ++k) {
    const Output& other = outputs_[k];
    if (o.target == OutputTarget::kStandardOutput &&
        other.target == OutputTarget::kStandardOutput) {
      throw InputError(fmt::format(
          "{} and {} both go to standard output; only one output may (the other needs a file)",
          Describe(other), Describe(o)));
    }
    if (SameTarget(o, other)) {
      throw InputError(fmt::format("{}: the same file as {}; each output needs its own file",
                                   Describe(o), Describe(other)));
    }
  }
  if (o.null_device) return;
  for (const InputFile& in : RecordedInputFiles()) {
    // By inode only while the input is still there: a removed input's inode
    // may since belong to another file.
    struct stat now;
    const bool same_inode =
        o.exists && in.has_identity && static_cast<uint64_t>(o.st.st_dev) == in.device &&
        static_cast<uint64_t>(o.st.st_ino) == in.inode && ::stat(in.path.c_str(), &now) == 0 &&
        static_cast<uint64_t>(now.st_dev) == in.device &&
        static_cast<uint64_t>(now.st_ino) == in.inode;
    if (same_inode || (!o.canonical.empty() && o.canonical == in.path)) {
      throw InputError(
          fmt::format("{}: is an input of this run ({}); an output never replaces an input",
                      Describe(o), in.path));
    }
  }
}

OutputFiles::Output& OutputFiles::Find(const std::string& path) {
  for (Output& o : outputs_)
    if (o.path == path) return o;
  throw std::logic_error("OutputFiles: '" + path + "' was never added");
}

const OutputFiles::Output& OutputFiles::Find(const std::string& path) const {
  return const_cast<OutputFiles*>(this)->Find(path);
}

void OutputFiles::Stage(const std::string& path, std::string content) {
  if (committed_) throw std::logic_error("OutputFiles::Stage after Commit");
  // Only /dev/null may be added twice: its outputs are staged in turn.
  for (Output& o : outputs_) {
    if (o.path == path && !o.content) {
      o.content = std::move(content);
      return;
    }
  }
  throw std::logic_error("OutputFiles: '" + path + "' was never added, or is staged already");
}

bool OutputFiles::WritesToStandardOutput() const {
  return std::any_of(outputs_.begin(), outputs_.end(),
                     [](const Output& o) { return o.target == OutputTarget::kStandardOutput; });
}

OutputTarget OutputFiles::TargetOf(const std::string& path) const { return Find(path).target; }

void OutputFiles::Commit() {
  if (committed_) throw std::logic_error("OutputFiles::Commit called twice");
  committed_ = true;
  for (const Output& o : outputs_) {
    if (!o.content) throw std::logic_error("no content was staged for " + Describe(o));
  }
  // Again: files may have come, gone or changed while the run computed.
  for (size_t i = 0; i < outputs_.size(); ++i) {
    Classify(&outputs_[i]);
    CheckAgainstInputsAndOthers(outputs_[i], i);
  }

  CreatedDirectories created;
  DirectoryLocks locks;
  std::optional<SignalGuard> signals;
  std::vector<Temporary> temporaries;
  std::vector<std::string> written_through, replaced;
  // What a failure leaves, for its message.
  auto consequence = [&] {
    if (!replaced.empty()) return "; already replaced: " + Join(replaced);
    if (!written_through.empty())
      return "; no regular output file was changed (already written through: " +
             Join(written_through) + ")";
    return std::string("; no output was written");
  };
  try {
    for (const Output& o : outputs_) created.Create(o);
    std::vector<size_t> directory_of(outputs_.size(), 0);
    for (size_t i = 0; i < outputs_.size(); ++i) {
      if (outputs_[i].target == OutputTarget::kReplace) directory_of[i] = locks.Open(outputs_[i]);
    }
    locks.LockAll();
    for (size_t d = 0; d < locks.size(); ++d) RemoveStaleTemporaries(locks.fd(d));
    signals.emplace();

    // 1. Every regular output's temporary, complete and on disk.
    for (size_t i = 0; i < outputs_.size(); ++i) {
      const Output& o = outputs_[i];
      if (o.target != OutputTarget::kReplace) continue;
      const int dir = locks.fd(directory_of[i]);
      int fd = -1;
      for (int attempt = 0; fd < 0; ++attempt) {
        Temporary t{i, dir, NextTemporaryName(), -1};
        t.slot = Publish(dir, t.name);
        fd = ::openat(dir, t.name.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
        if (fd >= 0) {
          temporaries.push_back(std::move(t));
          break;
        }
        const int e = errno;
        Unpublish(t.slot);
        if (e == EEXIST && attempt < 100) continue;
        throw InputError(fmt::format("{}: cannot create a temporary file in '{}': {}{}",
                                     Describe(o), o.directory, Errno(e), consequence()));
      }
      if (o.exists) {
        // The replaced file's owner, group and mode; the owner only where
        // the process may give files away (root), the group where it is a
        // member of it.
        if (::fchown(fd, o.st.st_uid, o.st.st_gid) != 0 &&
            ::fchown(fd, static_cast<uid_t>(-1), o.st.st_gid) != 0) {
          // Neither: the new file has this process's owner and group.
        }
        ::fchmod(fd, o.st.st_mode & 07777);
      }
      int e = WriteAll(fd, *o.content);
      if (e == 0 && ::fsync(fd) != 0) e = errno;
      if (::close(fd) != 0 && e == 0) e = errno;
      if (e != 0)
        throw InputError(
            fmt::format("{}: cannot write: {}{}", Describe(o), Errno(e), consequence()));
    }

    // 2. Streams and devices, which cannot be rolled back.
    for (const Output& o : outputs_) {
      if (o.target == OutputTarget::kReplace) continue;
      int e = 0;
      if (o.target == OutputTarget::kStandardOutput && standard_output_ != &std::cout) {
        standard_output_->write(o.content->data(), static_cast<std::streamsize>(o.content->size()));
        standard_output_->flush();
        if (!*standard_output_) e = EIO;
      } else if (o.target == OutputTarget::kStandardOutput) {
        std::cout.flush();
        e = WriteAll(STDOUT_FILENO, *o.content);
      } else {
        const int fd = ::open(o.path.c_str(), O_WRONLY | O_TRUNC | O_NOCTTY | O_CLOEXEC);
        if (fd < 0) {
          e = errno;
        } else {
          e = WriteAll(fd, *o.content);
          struct stat st;
          if (e == 0 && ::fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && ::fsync(fd) != 0) e = errno;
          if (::close(fd) != 0 && e == 0) e = errno;
        }
      }
      if (e != 0) {
        throw InputError(
            fmt::format("{}: cannot write{}: {}{}", Describe(o),
                        o.target == OutputTarget::kStandardOutput ? " to standard output" : "",
                        Errno(e), consequence()));
      }
      written_through.push_back(Describe(o));
    }

    // 3. All renames, then the directories on disk.
    {
      SignalBlock block;
      for (Temporary& t : temporaries) {
        const Output& o = outputs_[t.output];
        if (::renameat(t.directory_fd, t.name.c_str(), t.directory_fd, o.name.c_str()) != 0) {
          throw InputError(fmt::format("{}: cannot replace the file: {}{}", Describe(o),
                                       Errno(errno), consequence()));
        }
        t.renamed = true;
        Unpublish(t.slot);
        replaced.push_back(Describe(o));
      }
    }
    for (size_t d = 0; d < locks.size(); ++d) ::fsync(locks.fd(d));
  } catch (...) {
    for (const Temporary& t : temporaries) {
      if (t.renamed) continue;
      ::unlinkat(t.directory_fd, t.name.c_str(), 0);
      Unpublish(t.slot);
    }
    if (replaced.empty()) created.RemoveAll();
    throw;
  }
}

}  // namespace bifctl

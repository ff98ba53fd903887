#include "core/output.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <sys/file.h>
#include <sys/syscall.h>
#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <memory>
#include <mutex>
#include <set>
#include <thread>

#include "core/error.hpp"

namespace fapbayes {

namespace fs = std::filesystem;

std::string TemporaryPathBeside(const std::string& path, bool keep_extension) {
  static std::atomic<unsigned> counter{0};
  const fs::path p(path);
  const std::string tag = ".tmp" + std::to_string(::getpid()) + "_" + std::to_string(counter++);
  const std::string name = keep_extension ? "." + p.stem().string() + tag + p.extension().string() : "." + p.filename().string() + tag;
  return (p.parent_path() / name).string();
}

namespace {
// The registry of temporary paths. Its mutex is taken for good by the
// signal thread, so that no new temporary appears while it cleans up.
struct Temporaries {
  std::mutex mutex;
  std::multiset<std::string> paths;
};
Temporaries& Registry() {
  static Temporaries* registry = new Temporaries;  // never destroyed: the signal thread may use it during exit
  return *registry;
}
// Held by CommitGuard while outputs are renamed into place; the signal
// thread takes it (for good) before the clean-up, so a set's renames are
// never cut in two by SIGINT, SIGTERM or SIGHUP. Taken before the
// registry's mutex, never after.
std::mutex& CommitMutex() {
  static std::mutex* mutex = new std::mutex;
  return *mutex;
}
// Set by the signal thread as soon as a signal is taken: a commit that it
// waited for then ends its thread's work there, so that the process ends
// as the signal asks (not with the exit status of work it went on with).
std::atomic<bool> g_signalled{false};
}  // namespace

void RegisterTemporary(const std::string& path) {
  Temporaries& r = Registry();
  const std::lock_guard<std::mutex> lock(r.mutex);
  r.paths.insert(path);
}

void ForgetTemporary(const std::string& path) {
  Temporaries& r = Registry();
  const std::lock_guard<std::mutex> lock(r.mutex);
  const auto it = r.paths.find(path);
  if (it != r.paths.end()) r.paths.erase(it);
}

std::vector<std::string> RegisteredTemporaries() {
  Temporaries& r = Registry();
  const std::lock_guard<std::mutex> lock(r.mutex);
  return {r.paths.begin(), r.paths.end()};
}

namespace {
// The other threads are stopped before the clean-up (so that none makes a
// file again after it), by a signal whose handler counts itself and waits
// for the end. From then on the clean-up uses system calls only (a stopped
// thread may hold the allocator's lock).
std::atomic<int> g_stopped{0};
extern "C" void StopThisThread(int) {
  g_stopped.fetch_add(1);
  for (;;) ::pause();
}

// The ids of this process's threads (at most `max`), from /proc/self/task.
int ThreadIds(pid_t* out, int max) {
  const int fd = ::open("/proc/self/task", O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return 0;
  int count = 0;
  alignas(8) char buffer[4096];
  for (long n; count < max && (n = ::getdents64(fd, buffer, sizeof buffer)) > 0;) {
    for (long at = 0; at < n && count < max;) {
      const auto* entry = reinterpret_cast<const struct dirent64*>(buffer + at);
      at += entry->d_reclen;
      pid_t id = 0;
      const char* c = entry->d_name;
      for (; *c >= '0' && *c <= '9'; ++c) id = id * 10 + (*c - '0');
      if (*c == '\0' && id > 0) out[count++] = id;
    }
  }
  ::close(fd);
  return count;
}

void StopOtherThreads() {
  constexpr int kMax = 1024;
  static pid_t stopped[kMax];
  int signalled = 0;
  const pid_t self = static_cast<pid_t>(::syscall(SYS_gettid));
  for (int round = 0; round < 100; ++round) {  // threads may start while others are being stopped
    pid_t ids[kMax];
    const int n = ThreadIds(ids, kMax);
    int added = 0;
    for (int k = 0; k < n; ++k) {
      bool known = ids[k] == self;
      for (int j = 0; j < signalled && !known; ++j) known = stopped[j] == ids[k];
      if (known || signalled == kMax) continue;
      if (::syscall(SYS_tgkill, ::getpid(), ids[k], SIGRTMIN) == 0) {
        stopped[signalled++] = ids[k];
        ++added;
      }
    }
    // Each signalled thread counts itself once its handler runs (a thread in a long system call: up to 0.5 s).
    for (int wait = 0; wait < 500 && g_stopped.load() < signalled; ++wait) ::usleep(1000);
    if (added == 0) return;
  }
}

// Removes `name` (relative to the folder `parent`) and, for a folder, all it holds; system calls only.
void RemoveTree(int parent, const char* name, int depth = 0) {
  if (::unlinkat(parent, name, 0) == 0 || (errno != EISDIR && errno != EPERM) || depth > 64) return;
  const int fd = ::openat(parent, name, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
  if (fd < 0) return;
  alignas(8) char buffer[4096];
  for (int pass = 0; pass < 10000; ++pass) {  // entries are removed while the folder is read: read it again until empty
    ::lseek(fd, 0, SEEK_SET);
    bool any = false;
    for (long n; (n = ::getdents64(fd, buffer, sizeof buffer)) > 0;) {
      for (long at = 0; at < n;) {
        const auto* entry = reinterpret_cast<const struct dirent64*>(buffer + at);
        at += entry->d_reclen;
        const char* e = entry->d_name;
        if (e[0] == '.' && (e[1] == '\0' || (e[1] == '.' && e[2] == '\0'))) continue;
        any = true;
        RemoveTree(fd, e, depth + 1);
      }
    }
    if (!any) break;
  }
  ::close(fd);
  ::unlinkat(parent, name, AT_REMOVEDIR);
}
}  // namespace

void RemoveTemporariesOnSignals() {
  sigset_t set;
  sigemptyset(&set);
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
    struct sigaction current {};
    // A signal the parent ignores (SIGINT of a background job) stays ignored.
    if (::sigaction(sig, nullptr, &current) == 0 && current.sa_handler == SIG_IGN) continue;
    sigaddset(&set, sig);
  }
  struct sigaction stop {};
  stop.sa_handler = StopThisThread;
  sigemptyset(&stop.sa_mask);
  ::sigaction(SIGRTMIN, &stop, nullptr);
  ::pthread_sigmask(SIG_BLOCK, &set, nullptr);
  std::thread([set] {
    int sig = 0;
    while (::sigwait(&set, &sig) != 0) {
    }
    g_signalled.store(true);
    CommitMutex().lock();  // a commit in progress ends first; none starts after this
    Temporaries& r = Registry();
    r.mutex.lock();  // kept: nothing registers after this
    const std::vector<std::string> paths(r.paths.begin(), r.paths.end());  // copied while no thread is stopped
    StopOtherThreads();
    for (const std::string& path : paths) RemoveTree(AT_FDCWD, path.c_str());
    // End as the signal would have.
    ::signal(sig, SIG_DFL);
    sigset_t one;
    sigemptyset(&one);
    sigaddset(&one, sig);
    ::pthread_sigmask(SIG_UNBLOCK, &one, nullptr);
    ::raise(sig);
    ::_exit(128 + sig);
  }).detach();
}

TemporaryPath::TemporaryPath(std::string path) : path_(std::move(path)) { RegisterTemporary(path_); }

TemporaryPath::~TemporaryPath() {
  if (!keep_) {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  ForgetTemporary(path_);
}

void TemporaryPath::Keep() { keep_ = true; }

std::string FollowLinks(const std::string& path) {
  fs::path p(path);
  for (int hops = 0;; ++hops) {
    std::error_code ec;
    if (!fs::is_symlink(fs::symlink_status(p, ec))) return p.string();
    if (hops == 40) throw InputError(path, "is a loop of symbolic links; expected a file name or a link to one");
    const fs::path target = fs::read_symlink(p, ec);
    if (ec) return p.string();
    p = target.is_absolute() ? target : p.parent_path() / target;
  }
}

namespace {
// FollowLinks, with "" for a loop of links.
std::string LinkEnd(const std::string& path) {
  try {
    return FollowLinks(path);
  } catch (const InputError&) {
    return "";
  }
}
// A path as one spelling: absolute, links followed where they exist, "." and ".." folded.
fs::path OneSpelling(const std::string& path) {
  std::error_code ec;
  const fs::path p = fs::weakly_canonical(fs::absolute(path, ec), ec);
  return ec ? fs::absolute(path).lexically_normal() : p;
}
// True when `inner` lies in the folder `outer` (both in one spelling).
bool Inside(const fs::path& inner, const fs::path& outer) {
  const auto rel = inner.lexically_relative(outer);
  return !rel.empty() && *rel.begin() != ".." && rel != ".";
}
// "-", devices and pipes are written in place: they destroy nothing and may be named twice.
bool WrittenInPlace(const std::string& path) {
  if (path == "-" || path.rfind("/dev/", 0) == 0 || path.rfind("/proc/", 0) == 0) return true;
  std::error_code ec;
  const auto status = fs::status(path, ec);
  return fs::exists(status) && !fs::is_regular_file(status) && !fs::is_directory(status);
}
}  // namespace

std::string OutputOverlap(const std::string& output, const std::string& input) {
  if (WrittenInPlace(output) || input == "-") return "";
  std::error_code ec;
  if (!fs::exists(output, ec) || !fs::exists(input, ec)) return "";
  if (fs::equivalent(output, input, ec)) return "is the input " + input;
  if (fs::is_directory(output, ec) && Inside(OneSpelling(input), OneSpelling(output))) return "holds the input " + input;
  return "";
}

std::string OutputsOverlap(const std::string& a, const std::string& b) {
  if (WrittenInPlace(a) || WrittenInPlace(b)) return "";
  const std::string a_path = LinkEnd(a), b_path = LinkEnd(b);
  if (a_path.empty() || b_path.empty()) return "";  // a loop of links is reported by the output check itself
  const fs::path x = OneSpelling(a_path), y = OneSpelling(b_path);
  std::error_code ec;
  if (x == y || fs::equivalent(x, y, ec)) return "are the same file";
  if (Inside(x, y) || Inside(y, x)) return "are one inside the other";
  return "";
}

void MoveFolderIntoPlace(const std::string& temp, const std::string& target_path, bool replace) {
  const std::string target = FollowLinks(target_path);  // a link to a folder is kept; its target is replaced
  std::error_code ec;
  const auto status = fs::status(target, ec);
  const auto raced = [&] {
    return InputError(target_path, "appeared while this run worked (another run writing the same output?); this run's output was not moved into place");
  };
  if (fs::exists(status) && !fs::is_directory(status)) throw InputError(target_path, "exists and is not a folder; this run's output was not moved into place");
  if (fs::exists(status) && !fs::is_empty(target, ec)) {
    if (!replace) throw raced();
    if (::renameat2(AT_FDCWD, temp.c_str(), AT_FDCWD, target.c_str(), RENAME_EXCHANGE) != 0) {
      if (errno != EINVAL && errno != ENOSYS) throw InputError(target_path, std::string("cannot replace the folder: ") + std::strerror(errno));
      // A file system without the exchange: the old folder aside, the new one in.
      const std::string old = TemporaryPathBeside(target);
      RegisterTemporary(old);
      if (std::rename(target.c_str(), old.c_str()) != 0 || std::rename(temp.c_str(), target.c_str()) != 0) {
        const std::string reason = std::strerror(errno);
        std::rename(old.c_str(), target.c_str());
        ForgetTemporary(old);
        throw InputError(target_path, "cannot replace the folder: " + reason);
      }
      fs::remove_all(old, ec);
      ForgetTemporary(old);
      return;
    }
    fs::remove_all(temp, ec);  // the old folder, now at the temporary name
    return;
  }
  // Absent or empty: an empty folder is removed first, and the move fails if anything took its place meanwhile.
  if (fs::exists(status) && ::rmdir(target.c_str()) != 0) throw raced();
  if (::renameat2(AT_FDCWD, temp.c_str(), AT_FDCWD, target.c_str(), RENAME_NOREPLACE) != 0) {
    if (errno == EEXIST || errno == ENOTEMPTY) throw raced();
    if (errno != EINVAL && errno != ENOSYS) throw InputError(target_path, std::string("cannot move the finished output into place: ") + std::strerror(errno));
    if (fs::exists(target, ec)) throw raced();
    if (std::rename(temp.c_str(), target.c_str()) != 0) {
      throw InputError(target_path, std::string("cannot move the finished output into place: ") + std::strerror(errno));
    }
  }
}

AtomicOutput::AtomicOutput(std::string path, std::ostream* standard_output, bool defer_standard_output)
    : path_(std::move(path)), standard_output_(standard_output ? standard_output : &std::cout) {
  // The names of the process's own standard streams are those streams
  // (a rename over /dev/stdout would replace the link itself).
  if (path_ == "/dev/stdout" || path_ == "/dev/fd/1" || path_ == "/proc/self/fd/1") path_ = "-";
  if (path_ == "/dev/stderr" || path_ == "/dev/fd/2" || path_ == "/proc/self/fd/2") {
    path_ = "-";
    standard_output_ = &std::cerr;
  }
  if (path_ == "-") {
    if (!defer_standard_output) return;
    deferred_ = true;
    // An unlinked file: gone with the process, whatever ends it.
    const char* dir = std::getenv("TMPDIR");
    for (const std::string& folder : {std::string(dir && *dir ? dir : "/tmp"), std::string("/tmp")}) {
      std::string name = folder + "/fapbayes-stdout-XXXXXX";
      const int fd = ::mkstemp(name.data());
      if (fd < 0) continue;
      file_.open(name, std::ios::binary | std::ios::in | std::ios::out | std::ios::trunc);
      ::unlink(name.c_str());
      ::close(fd);
      if (file_) return;
      file_.clear();
    }
    return;  // no temporary file: held in memory_
  }
  std::error_code ec;
  const auto status = std::filesystem::status(path_, ec);
  if (std::filesystem::is_directory(status)) throw InputError(path_, "cannot write the output: this is a folder; expected a file name");
  const bool system = path_.rfind("/dev/", 0) == 0 || path_.rfind("/proc/", 0) == 0;
  direct_ = std::filesystem::exists(status) && (system || !std::filesystem::is_regular_file(status));
  // A link elsewhere (dangling or not): where it leads is replaced (atomically), the link kept.
  if (!direct_ && std::filesystem::is_symlink(std::filesystem::symlink_status(path_, ec))) {
    target_ = FollowLinks(path_);
    const std::filesystem::path parent = std::filesystem::path(target_).parent_path();
    if (!parent.empty() && !std::filesystem::is_directory(parent, ec)) {
      throw InputError(path_, "cannot write the output: the link leads to " + target_ + ", whose folder does not exist");
    }
  }
  temp_path_ = direct_ ? path_ : TemporaryPathBeside(target_.empty() ? path_ : target_);
  if (!direct_) RegisterTemporary(temp_path_);
  file_.open(temp_path_, direct_ ? std::ios::binary | std::ios::out : std::ios::binary | std::ios::out | std::ios::trunc);
  if (!file_) {
    const std::string reason = std::strerror(errno);
    if (!direct_) ForgetTemporary(temp_path_);
    throw InputError(path_, "cannot create output file: " + reason);
  }
}

AtomicOutput::~AtomicOutput() {
  if (path_ != "-" && !committed_ && !direct_) {
    file_.close();
    std::remove(temp_path_.c_str());
    ForgetTemporary(temp_path_);
  }
}

std::ostream& AtomicOutput::stream() {
  if (path_ != "-") return file_;
  if (!deferred_) return *standard_output_;
  return file_.is_open() ? static_cast<std::ostream&>(file_) : memory_;
}

std::string AtomicOutput::Folder() const {
  if (path_ == "-" || direct_) return "";
  const fs::path p(target_.empty() ? path_ : target_);
  return p.has_parent_path() ? p.parent_path().string() : ".";
}

void AtomicOutput::Finish() {
  if (finished_) return;
  finished_ = true;
  if (path_ == "-") {
    if (deferred_) {
      stream().flush();
      if (!stream()) throw InputError("standard output", "cannot hold the output until the files are written: write error in the temporary folder (disk full?)");
      return;
    }
    standard_output_->flush();
    if (!*standard_output_) throw InputError("standard output", "write error (disk full, or the reader of a pipe gone?): the output is incomplete");
    return;
  }
  file_.flush();
  const bool ok = static_cast<bool>(file_);
  file_.close();
  if (direct_) {
    committed_ = true;
    if (!ok || file_.fail()) throw InputError(path_, "write error (disk full?): the output is incomplete");
    return;
  }
  if (!ok || file_.fail()) throw InputError(path_, "write error (disk full?); nothing was written");
  // The data on disk before the rename makes it visible (else a crash could leave an empty file in place of the old one).
  const int fd = ::open(temp_path_.c_str(), O_RDONLY | O_CLOEXEC);
  const bool synced = fd >= 0 && ::fsync(fd) == 0;
  const std::string reason = std::strerror(errno);
  if (fd >= 0) ::close(fd);
  if (!synced) throw InputError(path_, "write error (" + reason + "); nothing was written");
}

void AtomicOutput::Publish() {
  if (committed_) return;
  committed_ = true;
  if (path_ == "-") {
    if (!deferred_) return;
    if (file_.is_open()) {
      file_.seekg(0);
      if (file_.peek() != std::char_traits<char>::eof()) *standard_output_ << file_.rdbuf();
      file_.close();
    } else if (memory_.tellp() > 0) {  // inserting an empty buffer would set failbit
      *standard_output_ << memory_.rdbuf();
    }
    standard_output_->flush();
    if (!*standard_output_) throw InputError("standard output", "write error (disk full, or the reader of a pipe gone?): the output is incomplete");
    return;
  }
  if (std::rename(temp_path_.c_str(), (target_.empty() ? path_ : target_).c_str()) != 0) {
    const std::string reason = std::strerror(errno);
    std::remove(temp_path_.c_str());
    ForgetTemporary(temp_path_);
    throw InputError(path_, "cannot create output file: " + reason);
  }
  ForgetTemporary(temp_path_);
}

void AtomicOutput::Commit() {
  Finish();
  if (path_ == "-") return Publish();  // deferred: copied out now
  if (committed_) return;                // a device: written in place
  const CommitGuard guard({Folder()});
  Publish();
  guard.SyncFolders();
}

CommitGuard::CommitGuard(const std::vector<std::string>& folders) {
  // Sorted and once each (two runs lock in one order: no deadlock); before the process lock, so a signal never waits for another run.
  std::set<std::string> unique;
  for (const std::string& f : folders) {
    if (f.empty()) continue;
    std::error_code ec;
    const fs::path canonical = fs::weakly_canonical(fs::absolute(f, ec), ec);
    unique.insert(ec ? f : canonical.string());
  }
  for (const std::string& folder : unique) {
    const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0) continue;
    while (::flock(fd, LOCK_EX) != 0 && errno == EINTR) {
    }
    fds_.push_back(fd);
  }
  CommitMutex().lock();
}

CommitGuard::~CommitGuard() {
  CommitMutex().unlock();
  for (int fd : fds_) ::close(fd);  // the flock goes with the descriptor
  // A signal arrived during the renames: the signal thread, which waited for them, now ends the process.
  while (g_signalled.load()) ::pause();
}

void CommitGuard::SyncFolders() const {
  for (int fd : fds_) ::fsync(fd);
}

OutputSet::OutputSet(std::ostream* standard_output) : standard_output_(standard_output) {}

AtomicOutput& OutputSet::Add(const std::string& path) {
  outputs_.push_back(std::make_unique<AtomicOutput>(path, standard_output_, true));
  return *outputs_.back();
}

void OutputSet::Commit() {
  // Every temporary file written, checked and synced first; then the renames; standard output last.
  for (auto& out : outputs_) out->Finish();
  {
    std::vector<std::string> folders;
    for (const auto& out : outputs_) folders.push_back(out->Folder());
    const CommitGuard guard(folders);
    for (auto& out : outputs_) {
      if (out->path() != "-") out->Publish();
    }
    guard.SyncFolders();
  }
  for (auto& out : outputs_) {
    if (out->path() == "-") out->Publish();
  }
}

void WriteFileAtomically(const std::string& path, const std::string& contents) {
  AtomicOutput out(path);
  out.stream() << contents;
  out.Commit();
}

void WriteFilesAtomically(const std::vector<std::pair<std::string, std::string>>& files, std::ostream* standard_output) {
  OutputSet set(standard_output);
  for (const auto& [path, contents] : files) {
    AtomicOutput& out = set.Add(path);
    out.stream() << contents;
    out.stream().flush();
    if (!out.stream()) throw InputError(path == "-" ? "standard output" : path, "write error (disk full?); none of the outputs was written");
  }
  set.Commit();
}

void CheckWritten(const std::ostream& stream, const std::string& where) {
  if (stream) return;
  // Standard output and devices are written in place: part of the output is out. A file's temporary is not renamed: nothing is.
  if (where == "standard output") throw WriteError(where + ": write error (disk full, or the reader of a pipe gone?): the output is incomplete");
  if (where.rfind("/dev/", 0) == 0 || where.rfind("/proc/", 0) == 0) throw WriteError(where + ": write error (disk full?): the output is incomplete");
  throw WriteError(where + ": write error (disk full?); nothing was written");
}

std::string OutputFileProblem(const std::string& given) {
  if (given == "-") return "";
  const std::string path = LinkEnd(given);
  if (path.empty()) return "is a loop of symbolic links";
  std::error_code ec;
  const auto status = fs::status(path, ec);
  if (fs::is_directory(status)) return "is a folder; expected a file name";
  if (fs::exists(status) && !fs::is_regular_file(status)) return "";  // a device or a pipe: written in place
  const fs::path parent = fs::path(path).has_parent_path() ? fs::path(path).parent_path() : fs::path(".");
  if (!fs::is_directory(parent, ec)) return "its folder " + parent.string() + " does not exist";
  if (::access(parent.c_str(), W_OK) != 0) return "its folder " + parent.string() + " is not writable";
  if (fs::exists(status) && ::access(path.c_str(), W_OK) != 0) return "it exists and is not writable";
  return "";
}

std::string OutputFolderProblem(const std::string& given) {
  const std::string path = LinkEnd(given);
  if (path.empty()) return "is a loop of symbolic links";
  std::error_code ec;
  const auto status = fs::status(path, ec);
  if (fs::exists(status) && !fs::is_directory(status)) return "is a file; expected a folder";
  if (fs::is_directory(status)) return ::access(path.c_str(), W_OK | X_OK) == 0 ? "" : "is not writable";
  fs::path parent = fs::absolute(path, ec).lexically_normal().parent_path();
  while (!parent.empty() && !fs::exists(parent, ec) && parent != parent.root_path()) parent = parent.parent_path();
  if (fs::exists(parent, ec) && !fs::is_directory(parent, ec)) return parent.string() + " is a file; expected a folder";
  if (::access(parent.c_str(), W_OK | X_OK) != 0) return "its folder " + parent.string() + " is not writable";
  return "";
}

}  // namespace fapbayes

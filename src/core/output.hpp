// Output files that appear whole or not at all.
//
// AtomicOutput writes to a temporary file beside the target and renames it
// over the target in Commit(); if Commit() is never reached (an exception,
// a crash of the batch), the temporary file is removed and the target is
// left as it was. The path "-" means standard output (written directly),
// and so do /dev/stdout, /dev/fd/1 and /proc/self/fd/1 (/dev/stderr and
// its kin: standard error), whatever they lead to. A target that exists
// under /dev or /proc, or is not a regular file (a device such as
// /dev/full, a named pipe), cannot be replaced, only written to. A
// symbolic link elsewhere is kept: its target is replaced. Every write is
// checked at Commit.
#pragma once

#include <fstream>
#include <memory>
#include <sstream>
#include <ostream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace fapbayes {

class AtomicOutput {
 public:
  // `standard_output` is what "-" writes to (std::cout unless a test says
  // otherwise). With `defer_standard_output` (an output of a set), "-" is
  // held in an unlinked temporary file (TMPDIR, else /tmp; memory when
  // neither can be made) and copied out by Publish(), after the files.
  explicit AtomicOutput(std::string path, std::ostream* standard_output = nullptr, bool defer_standard_output = false);
  ~AtomicOutput();
  AtomicOutput(const AtomicOutput&) = delete;
  AtomicOutput& operator=(const AtomicOutput&) = delete;

  std::ostream& stream();
  // Flushes, checks for write errors, closes the temporary file and syncs
  // it to disk (fsync); the target is not touched yet. Throws InputError
  // naming the path when the file cannot be written. Idempotent.
  void Finish();
  // Finish(), then the rename into place (under CommitGuard). Throws
  // InputError naming the path when the file cannot be written.
  void Commit();
  const std::string& path() const { return path_; }
  // The folder the rename writes into ("" for "-" and devices).
  std::string Folder() const;

 private:
  friend class OutputSet;
  // The rename into place (or, for deferred "-", the copy out).
  void Publish();

  std::string path_;
  std::string temp_path_;
  std::fstream file_;
  std::ostream* standard_output_;
  bool committed_ = false;
  bool finished_ = false;
  bool direct_ = false;  // a device or pipe: written in place
  bool deferred_ = false;  // "-" held until Publish()
  std::string target_;   // what a symbolic link path leads to (replaced instead of the link)
  std::stringstream memory_;  // deferred "-" when no temporary file could be made
};

// Several outputs committed together, written as the work goes: Add()
// opens each at its temporary name; Commit() finishes (fsync) every one
// and only then renames them all into place, with SIGINT, SIGTERM and
// SIGHUP held off until the last rename and other runs' commits into the
// same folders waiting (CommitGuard), then syncs the folders. "-" is
// copied to standard output last. An error or a signal before Commit()
// leaves none of the files. SIGKILL or a power cut between two renames
// can still leave some new and some old: the kernel has no rename of
// several files at once.
class OutputSet {
 public:
  explicit OutputSet(std::ostream* standard_output = nullptr);
  // A new output; call its Finish() once written to release its file
  // (a set may hold thousands); Commit() finishes the rest.
  AtomicOutput& Add(const std::string& path);
  void Commit();

 private:
  std::ostream* standard_output_;
  std::vector<std::unique_ptr<AtomicOutput>> outputs_;
};

// Held while outputs are renamed into place: the signal clean-up waits for
// it (so a signal never falls between two renames of one set), and an
// advisory lock (flock) on each folder makes another process's commit into
// the same folders wait (two concurrent runs: one's set then the other's,
// never a mix). File systems without flock: the process lock only.
class CommitGuard {
 public:
  explicit CommitGuard(const std::vector<std::string>& folders);
  ~CommitGuard();
  CommitGuard(const CommitGuard&) = delete;
  CommitGuard& operator=(const CommitGuard&) = delete;
  // fsync of each folder (the renames made durable); errors ignored.
  void SyncFolders() const;

 private:
  std::vector<int> fds_;
};

// Writes a whole string atomically.
void WriteFileAtomically(const std::string& path, const std::string& contents);

// An OutputSet of whole strings.
void WriteFilesAtomically(const std::vector<std::pair<std::string, std::string>>& files, std::ostream* standard_output = nullptr);

// A hidden name beside `path` for its temporary file or folder:
// "." + name + ".tmp<pid>_<n>" (n counts up, process-wide and thread-safe);
// with `keep_extension`, the extension stays last (".clip.tmp12_0.avi"), for
// writers that choose the format by it.
std::string TemporaryPathBeside(const std::string& path, bool keep_extension = false);

// Temporary files and folders that a signal must not leave behind. Register
// a path before creating it and forget it once it is renamed into place or
// removed. After RemoveTemporariesOnSignals(), SIGINT, SIGTERM and SIGHUP
// remove every registered path (folders with what they hold) and then end
// the process as the signal would have (exit status 128 + the signal).
void RegisterTemporary(const std::string& path);
void ForgetTemporary(const std::string& path);
// The paths registered now (for tests).
std::vector<std::string> RegisteredTemporaries();
// Blocks those three signals in the calling thread, and so in every thread
// it starts afterwards, and starts the thread that waits for them. Call it
// at the start of main, before any other thread exists. Programs that do
// not call it (the Python module, the tests) keep their signals as they are.
void RemoveTemporariesOnSignals();

// A registered temporary path that is removed (with what it holds) when
// the object goes out of scope, unless Keep() was called (it was moved
// into place).
class TemporaryPath {
 public:
  explicit TemporaryPath(std::string path);
  ~TemporaryPath();
  TemporaryPath(const TemporaryPath&) = delete;
  TemporaryPath& operator=(const TemporaryPath&) = delete;
  const std::string& path() const { return path_; }
  void Keep();

 private:
  std::string path_;
  bool keep_ = false;
};

// Moves the finished folder `temp` to `target` (both on one file system).
// When `target` does not exist, or is an empty folder, the move fails if
// another process made `target` meanwhile (so two runs never mix or replace
// each other's output silently). With `replace`, an existing `target`
// folder is exchanged with `temp` in one step (renameat2 RENAME_EXCHANGE:
// at every moment `target` is either the old or the new folder whole), and
// the old one, now at `temp`, is removed. InputError naming `target` when
// the move fails; `temp` is then left for the caller to remove.
void MoveFolderIntoPlace(const std::string& temp, const std::string& target, bool replace);

// A write that failed (disk full, pipe closed): not a bad input item, so a
// batch stops at once instead of going on.
class WriteError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};
// Throws WriteError naming `where` when `stream` has failed (call after writes
// so that a batch stops at the first failed one).
void CheckWritten(const std::ostream& stream, const std::string& where);

// What is wrong with `path` as an output file, before any work: "" when it
// can be written; else e.g. "is a folder", "its folder does not exist",
// "its folder is not writable". "-" (standard output) is always fine. A
// symbolic link is judged by where it leads (a dangling link: whether its
// target can be made; a loop of links is a problem).
std::string OutputFileProblem(const std::string& path);

// The same for a folder of outputs that is made when missing (with its
// missing parents): "" when it can be; else "is a file; expected a folder",
// "is not writable", "its folder P is not writable".
std::string OutputFolderProblem(const std::string& path);

// The path a chain of symbolic links starting at `path` ends at (`path`
// itself when it is no link; the last target need not exist). InputError
// naming `path` for a loop (more than 40 links).
std::string FollowLinks(const std::string& path);

// Whether writing `output` (a file or a folder of outputs) would destroy
// `input`: "" when not; else "is the input F" (the same file, however
// spelt: links, "..", hard links) or "holds the input F" (`input` lies in
// the folder `output`). "-", devices and paths that do not exist destroy
// nothing.
std::string OutputOverlap(const std::string& output, const std::string& input);
// Whether two outputs of one command are the same file, or one lies in the
// other (a folder of outputs): "" when not, else what they share.
std::string OutputsOverlap(const std::string& a, const std::string& b);

}  // namespace fapbayes

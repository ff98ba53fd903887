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
#include <ostream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace fapbayes {

class AtomicOutput {
 public:
  // `standard_output` is what "-" writes to (std::cout unless a test says otherwise).
  explicit AtomicOutput(std::string path, std::ostream* standard_output = nullptr);
  ~AtomicOutput();
  AtomicOutput(const AtomicOutput&) = delete;
  AtomicOutput& operator=(const AtomicOutput&) = delete;

  std::ostream& stream();
  // Flushes, checks for write errors and renames into place. Throws
  // InputError naming the path when the file cannot be written.
  void Commit();
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::string temp_path_;
  std::ofstream file_;
  std::ostream* standard_output_;
  bool committed_ = false;
  bool direct_ = false;  // a device or pipe: written in place
  std::string target_;   // what a symbolic link path leads to (replaced instead of the link)
};

// Writes a whole string atomically.
void WriteFileAtomically(const std::string& path, const std::string& contents);

// Several files committed together: every one is written to its temporary
// file first; only when all are written are they renamed into place (so an
// error leaves none of them).
void WriteFilesAtomically(const std::vector<std::pair<std::string, std::string>>& files);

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
// "its folder is not writable". "-" (standard output) is always fine.
std::string OutputFileProblem(const std::string& path);

}  // namespace fapbayes

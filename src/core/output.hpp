// Output files that appear whole or not at all.
//
// AtomicOutput writes to a temporary file beside the target and renames it
// over the target in Commit(); if Commit() is never reached (an exception,
// a crash of the batch), the temporary file is removed and the target is
// left as it was. The path "-" means standard output (written directly).
#pragma once

#include <fstream>
#include <ostream>
#include <string>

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
};

// Writes a whole string atomically.
void WriteFileAtomically(const std::string& path, const std::string& contents);

}  // namespace fapbayes

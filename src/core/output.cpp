#include "core/output.hpp"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>

#include "core/error.hpp"

namespace fapbayes {

namespace {
std::string TempPathFor(const std::string& path) {
  static std::atomic<unsigned> counter{0};
  const std::filesystem::path p(path);
  const std::string name = "." + p.filename().string() + ".tmp" + std::to_string(::getpid()) + "_" + std::to_string(counter++);
  return (p.parent_path() / name).string();
}
}  // namespace

AtomicOutput::AtomicOutput(std::string path, std::ostream* standard_output)
    : path_(std::move(path)), standard_output_(standard_output ? standard_output : &std::cout) {
  if (path_ == "-") return;
  temp_path_ = TempPathFor(path_);
  file_.open(temp_path_, std::ios::binary | std::ios::trunc);
  if (!file_) throw InputError(path_, std::string("cannot create output file: ") + std::strerror(errno));
}

AtomicOutput::~AtomicOutput() {
  if (path_ != "-" && !committed_) {
    file_.close();
    std::remove(temp_path_.c_str());
  }
}

std::ostream& AtomicOutput::stream() { return path_ == "-" ? *standard_output_ : static_cast<std::ostream&>(file_); }

void AtomicOutput::Commit() {
  if (path_ == "-") {
    standard_output_->flush();
    committed_ = true;
    return;
  }
  file_.flush();
  const bool ok = static_cast<bool>(file_);
  file_.close();
  if (!ok || file_.fail()) throw InputError(path_, "write error (disk full?); nothing was written");
  if (std::rename(temp_path_.c_str(), path_.c_str()) != 0) {
    const std::string reason = std::strerror(errno);
    std::remove(temp_path_.c_str());
    throw InputError(path_, "cannot create output file: " + reason);
  }
  committed_ = true;
}

void WriteFileAtomically(const std::string& path, const std::string& contents) {
  AtomicOutput out(path);
  out.stream() << contents;
  out.Commit();
}

}  // namespace fapbayes

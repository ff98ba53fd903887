#include "core/output.hpp"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <memory>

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
  // The names of the process's own standard streams are those streams
  // (a rename over /dev/stdout would replace the link itself).
  if (path_ == "/dev/stdout" || path_ == "/dev/fd/1" || path_ == "/proc/self/fd/1") path_ = "-";
  if (path_ == "/dev/stderr" || path_ == "/dev/fd/2" || path_ == "/proc/self/fd/2") {
    path_ = "-";
    standard_output_ = &std::cerr;
  }
  if (path_ == "-") return;
  std::error_code ec;
  const auto status = std::filesystem::status(path_, ec);
  if (std::filesystem::is_directory(status)) throw InputError(path_, "cannot write the output: this is a folder; expected a file name");
  const bool system = path_.rfind("/dev/", 0) == 0 || path_.rfind("/proc/", 0) == 0;
  direct_ = std::filesystem::exists(status) && (system || !std::filesystem::is_regular_file(status));
  // A link elsewhere: its target is replaced (atomically), the link kept.
  if (!direct_ && std::filesystem::is_symlink(std::filesystem::symlink_status(path_, ec))) {
    const auto target = std::filesystem::weakly_canonical(path_, ec);
    if (!ec) target_ = target.string();
  }
  temp_path_ = direct_ ? path_ : TempPathFor(target_.empty() ? path_ : target_);
  file_.open(temp_path_, direct_ ? std::ios::binary : std::ios::binary | std::ios::trunc);
  if (!file_) throw InputError(path_, std::string("cannot create output file: ") + std::strerror(errno));
}

AtomicOutput::~AtomicOutput() {
  if (path_ != "-" && !committed_ && !direct_) {
    file_.close();
    std::remove(temp_path_.c_str());
  }
}

std::ostream& AtomicOutput::stream() { return path_ == "-" ? *standard_output_ : static_cast<std::ostream&>(file_); }

void AtomicOutput::Commit() {
  if (path_ == "-") {
    standard_output_->flush();
    if (!*standard_output_) throw InputError("standard output", "write error (disk full, or the reader of a pipe gone?): the output is incomplete");
    committed_ = true;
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
  if (std::rename(temp_path_.c_str(), (target_.empty() ? path_ : target_).c_str()) != 0) {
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

void WriteFilesAtomically(const std::vector<std::pair<std::string, std::string>>& files) {
  // Every temporary file written and checked first; then the renames.
  std::vector<std::unique_ptr<AtomicOutput>> outputs;
  for (const auto& [path, contents] : files) {
    outputs.push_back(std::make_unique<AtomicOutput>(path));
    outputs.back()->stream() << contents;
    outputs.back()->stream().flush();
    if (!outputs.back()->stream()) throw InputError(path, "write error (disk full?); none of the outputs was written");
  }
  for (auto& out : outputs) out->Commit();
}

void CheckWritten(const std::ostream& stream, const std::string& where) {
  if (!stream) throw WriteError(where + ": write error (disk full, or the reader of a pipe gone?): the output is incomplete");
}

std::string OutputFileProblem(const std::string& path) {
  if (path == "-") return "";
  namespace fs = std::filesystem;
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

}  // namespace fapbayes

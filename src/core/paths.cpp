#include "core/paths.hpp"

#include <filesystem>
#include <system_error>

namespace fapbayes {

std::string ExecutableDirectory() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string() : exe.parent_path().string();
}

std::string ShippedFile(const std::string& relative, const std::string& source_tree) {
  const std::string exe_dir = ExecutableDirectory();
  if (!exe_dir.empty()) {
    const std::filesystem::path installed = std::filesystem::path(exe_dir) / ".." / "share" / "fapbayes" / relative;
    std::error_code ec;
    if (std::filesystem::is_regular_file(installed, ec)) return installed.lexically_normal().string();
  }
  return (std::filesystem::path(source_tree) / relative).string();
}

}  // namespace fapbayes

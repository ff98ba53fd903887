// Helpers for the tests: temporary folders, files, the shared reference
// folder, and faces built by hand.
#pragma once

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "landmarks/landmark_set.hpp"

namespace fapbayes::test {

namespace fs = std::filesystem;

// A fresh folder under the system's temporary directory, removed afterwards.
class TempDir {
 public:
  TempDir() {
    static int counter = 0;
    std::random_device rd;
    path_ = fs::temp_directory_path() / ("fapbayes_test_" + std::to_string(rd()) + "_" + std::to_string(counter++));
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  std::string operator/(const std::string& name) const { return (path_ / name).string(); }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

inline void WriteText(const std::string& path, const std::string& text) {
  fs::create_directories(fs::path(path).parent_path());
  std::ofstream(path, std::ios::binary) << text;
}

inline std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The repository, its shipped synthetic manifest and default model.
inline const std::string kRepo = FAPBAYES_SOURCE_DIR;
inline const std::string kManifest = kRepo + "/data/synthetic-ckplus/synthetic-manifest.csv";
inline const std::string kModel = kRepo + "/models/ckplus.json";

inline bool Contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// ../shared beside the repository, or "" when it is absent.
inline std::string SharedDir() {
  const fs::path p = fs::path(FAPBAYES_SOURCE_DIR).parent_path() / "shared";
  return fs::is_directory(p / "reference") ? p.string() : std::string();
}

#define FAPBAYES_REQUIRE_SHARED(dir)                                                                  \
  const std::string dir = ::fapbayes::test::SharedDir();                                             \
  if (dir.empty()) GTEST_SKIP() << "../shared is absent beside the repository: this test needs its reference data"

// Expects an InputError whose text contains every one of `parts`.
template <typename F>
void ExpectInputError(F&& f, std::initializer_list<std::string> parts) {
  try {
    f();
    ADD_FAILURE() << "expected an InputError";
  } catch (const InputError& e) {
    for (const auto& p : parts) EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << "message: " << e.what() << "\nmissing: " << p;
  }
}

// Runs the CLI in-process (argv without the program name).
struct CliResult {
  int status;
  std::string out;
  std::string err;
};
CliResult RunCli(const std::vector<std::string>& argv);
// Runs the built fapbayes executable through the shell; returns its exit
// status, stdout and stderr.
CliResult RunBinary(const std::string& arguments);
// Runs a shell command line; returns its exit status, stdout and stderr.
CliResult RunShell(const std::string& command);

// The mean neutral face of ../shared/reference/ckplus-neutral-shape.csv, as
// shipped in data/ (ES0 = 100, eye midpoint at the origin), shifted and scaled
// to an image-like position. Needs no shared folder.
LandmarkSet MeanNeutralFace(double scale = 1.0, double dx = 320, double dy = 240);

}  // namespace fapbayes::test

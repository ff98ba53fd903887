// The house rules that a compiler does not check.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

namespace fapbayes {
namespace {

// Library code does not know the command line: no string literal in src/
// names a flag ("--format"); the CLI says which flag a library error concerns.
TEST(Layout, NoStringInTheLibraryNamesACommandLineFlag) {
  const std::regex flag_in_string("\"[^\"]*--[a-z][^\"]*\"");
  int files = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(std::string(FAPBAYES_SOURCE_DIR) + "/src")) {
    const std::string ext = entry.path().extension().string();
    if (ext != ".cpp" && ext != ".hpp") continue;
    ++files;
    std::ifstream in(entry.path());
    std::string line;
    int number = 0;
    while (std::getline(in, line)) {
      ++number;
      const std::string code = line.substr(0, line.find("//"));
      EXPECT_FALSE(std::regex_search(code, flag_in_string)) << entry.path().string() << ":" << number << ": " << line;
    }
  }
  EXPECT_GT(files, 40);
}

}  // namespace
}  // namespace fapbayes

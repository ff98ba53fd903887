#include <gtest/gtest.h>

#include <random>
#include <sstream>

#include "core/error.hpp"
#include "core/text.hpp"

namespace fapbayes {
namespace {

// Every line of `text` through a LineReader: the lines, or "error N: message".
std::vector<std::string> ReadLines(const std::string& text) {
  std::istringstream in(text);
  LineReader reader(in, "t.csv");
  std::vector<std::string> out;
  while (true) {
    try {
      std::string_view line;
      if (!reader.Next(line)) break;
      out.emplace_back(line);
    } catch (const InputError& e) {
      out.push_back("error " + std::to_string(e.line()) + ": " + e.message());
    }
  }
  return out;
}

TEST(LineReader, LinesAcrossChunksAreWholeAndNumbered) {
  // Lines of random lengths (0 to 3 chunks long), some with CRLF, the last
  // without a newline: what comes out is what went in, in order.
  std::mt19937_64 rng(3);
  std::uniform_int_distribution<std::size_t> length(0, 3 * LineReader::kChunkBytes), small(0, 40);
  std::vector<std::string> lines;
  std::string text;
  for (int k = 0; k < 120; ++k) {
    const std::size_t n = k % 3 == 0 ? length(rng) : small(rng);
    std::string line(n, 'a');
    for (std::size_t i = 0; i < n; ++i) line[i] = static_cast<char>('a' + (i * 7 + static_cast<std::size_t>(k)) % 26);
    lines.push_back(line);
    text += line + (k % 5 == 1 ? "\r\n" : "\n");
  }
  text += "last";
  lines.push_back("last");
  EXPECT_EQ(ReadLines(text), lines);
  EXPECT_EQ(ReadLines(""), std::vector<std::string>{});
  EXPECT_EQ(ReadLines("\n\n"), (std::vector<std::string>{"", ""}));
  EXPECT_EQ(ReadLines("a\r\nb\r"), (std::vector<std::string>{"a", "b"}));
}

TEST(LineReader, LongLinesAndNulBytesAreErrorsNamingTheLineAndReadingGoesOn) {
  const std::string huge(LineReader::kMaxLineBytes + 10, 'x');
  const std::string exact(LineReader::kMaxLineBytes, 'y');
  const auto got = ReadLines("one\n" + huge + "\nthree\nfo" + std::string(1, '\0') + "ur\n" + exact + "\nsix\n");
  ASSERT_EQ(got.size(), 6u);
  EXPECT_EQ(got[0], "one");
  EXPECT_EQ(got[1], "error 2: line longer than 1 MiB");
  EXPECT_EQ(got[2], "three");
  EXPECT_EQ(got[3], "error 4: expected text, found binary data (a NUL byte)");
  EXPECT_EQ(got[4], exact);  // exactly the limit is allowed
  EXPECT_EQ(got[5], "six");
  // A NUL in a line that spans chunks, and a long last line without a newline.
  const std::string spanning = std::string(LineReader::kChunkBytes - 3, 'z') + std::string(1, '\0') + "zzzzzz";
  EXPECT_EQ(ReadLines("a\n" + spanning + "\nb\n" + huge),
            (std::vector<std::string>{"a", "error 2: expected text, found binary data (a NUL byte)", "b", "error 4: line longer than 1 MiB"}));
}

TEST(Csv, FieldsReuseTheirStringsAndMatchTheAllocatingSplit) {
  std::vector<std::string> fields;
  SplitCsvLine("a long enough field to leave SSO,b,\"c, d\",  e  ", {"x", 1}, fields);
  EXPECT_EQ(fields, (std::vector<std::string>{"a long enough field to leave SSO", "b", "c, d", "e"}));
  SplitCsvLine("1,,\"q\"\"q\"", {"x", 2}, fields);
  EXPECT_EQ(fields, (std::vector<std::string>{"1", "", "q\"q"}));
  EXPECT_EQ(fields, SplitCsvLine("1,,\"q\"\"q\"", {"x", 2}));
  EXPECT_THROW(SplitCsvLine("\"open", {"x", 3}, fields), InputError);
}

}  // namespace
}  // namespace fapbayes

// Resource bounds: a 10 MB line, a 1 GB file of digits, a manifest of
// 1,000,000 rows. Memory stays bounded (the executable runs under a 1.5 GB
// address-space limit), and every case ends in a clear error or a correct
// result, never a hang. The large cases are left out of sanitizer builds
// (instrumented, they would only be slow).
#include <gtest/gtest.h>

#include <fstream>

#include "test_util.hpp"

namespace fapbayes {
namespace {

using test::TempDir;

const std::string kGood = std::string(FAPBAYES_SOURCE_DIR) + "/tests/bad-inputs/landmarks/";


void WriteDigits(const std::string& path, std::size_t bytes) {
  std::ofstream out(path, std::ios::binary);
  const std::string chunk(1 << 20, '7');
  for (std::size_t written = 0; written < bytes; written += chunk.size()) out.write(chunk.data(), static_cast<std::streamsize>(std::min(chunk.size(), bytes - written)));
}

TEST(ResourceBounds, ATenMegabyteLineIsAnErrorNamingItsLine) {
  TempDir dir;
  const std::string row = "s,joy,strong,," + kGood + "good-neutral.txt," + kGood + "good-expressive.txt\n";
  {
    std::ofstream m(dir / "m.csv", std::ios::binary);
    m << "subject,emotion,intensity,gender,neutral,expressive\n" << row << std::string(10 << 20, 'x') << "\n" << row;
  }
  const auto r = test::RunCli({"extract", dir / "m.csv", "-o", dir / "out.csv"});
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find(dir / "m.csv:3: line longer than 1 MiB"), std::string::npos) << r.err;
  const std::string out = test::ReadAll(dir / "out.csv");
  EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 3);  // header and the two good rows
  WriteDigits(dir / "long.txt", 10 << 20);
  const auto l = test::RunCli({"extract", "--neutral", dir / "long.txt", "--expressive", dir / "long.txt"});
  EXPECT_EQ(l.status, 1);
  EXPECT_NE(l.err.find(dir / "long.txt:1: unrecognised landmark file"), std::string::npos) << l.err.substr(0, 300);
}

#ifndef FAPBAYES_SANITIZED
// Runs the binary under a 1.5 GB address-space limit (KiB) through the shell.
test::CliResult Limited(const std::string& args) { return test::RunShell("ulimit -v 1500000; " + std::string(FAPBAYES_BINARY) + " " + args); }

TEST(ResourceBounds, AGigabyteOfDigitsIsRefusedWithBoundedMemory) {
  TempDir dir;
  WriteDigits(dir / "digits", std::size_t{1} << 30);
  const std::string d = dir / "digits";
  auto r = Limited("extract --neutral " + d + " --expressive " + d);
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find(d + ": file is larger than 64 MiB"), std::string::npos) << r.err;
  r = Limited("classify " + std::string(FAPBAYES_SOURCE_DIR) + "/data/synthetic-ckplus/synthetic-manifest.csv --model " + d);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find(d + ": file is larger than 64 MiB"), std::string::npos) << r.err;
  r = Limited("extract " + d);  // read as a manifest: one endless line
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find(d + ":1: line longer than 1 MiB"), std::string::npos) << r.err;
  r = Limited("classify " + d);  // a FAP table? no: the same, as a manifest
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find(d + ":1: line longer than 1 MiB"), std::string::npos) << r.err;
}

TEST(ResourceBounds, AMillionRowManifestStreamsInBoundedMemory) {
  TempDir dir;
  {
    std::ofstream m(dir / "m.csv", std::ios::binary);
    m << "subject,emotion,intensity,gender,neutral,expressive,id\n";
    for (int i = 0; i < 1000000; ++i) m << "s" << i % 500 << ",joy,strong,,good-neutral.txt,good-expressive.txt,r" << i << "\n";
  }
  test::fs::copy_file(kGood + "good-neutral.txt", dir / "good-neutral.txt");
  test::fs::copy_file(kGood + "good-expressive.txt", dir / "good-expressive.txt");
  const auto r = Limited("extract " + (dir / "m.csv") + " -o " + (dir / "faps.csv"));
  EXPECT_EQ(r.status, 0) << r.err;
  std::ifstream in(dir / "faps.csv");
  std::size_t lines = 0;
  std::string line, last;
  while (std::getline(in, line)) {
    ++lines;
    last.swap(line);
  }
  EXPECT_EQ(lines, 1000001u);
  EXPECT_EQ(last.rfind("r999999,s499,joy,strong,unknown,", 0), 0u) << last.substr(0, 60);
  // And the table it wrote classifies in bounded memory too.
  const auto c = Limited("classify " + (dir / "faps.csv") + " -o " + (dir / "p.csv"));
  EXPECT_EQ(c.status, 0) << c.err;
  EXPECT_NE(c.err.find("of 1000000 labelled samples correct"), std::string::npos) << c.err;
}
#endif

}  // namespace
}  // namespace fapbayes

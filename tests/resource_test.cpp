// Resource bounds: a 10 MB line, a 1 GB file of digits, a manifest of
// 1,000,000 rows. Memory stays bounded (the executable runs under a 1.5 GB
// address-space limit), and every case ends in a clear error or a correct
// result, never a hang. The large cases are left out of sanitizer builds
// (instrumented, they would only be slow).
#include <gtest/gtest.h>

#include <fstream>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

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
// Runs the binary under an address-space limit (KiB; 1.5 GB unless given)
// through the shell. With glibc's malloc arenas at 2: each arena reserves
// 64 MB of address space, and how many a run makes depends on how its
// threads happen to contend (the machine's load), not on what it holds.
test::CliResult Limited(const std::string& args, long kib = 1500000) {
  return test::RunShell("ulimit -v " + std::to_string(kib) + "; MALLOC_ARENA_MAX=2 " + std::string(FAPBAYES_BINARY) + " " + args);
}

std::size_t Count(const std::string& text, const std::string& part) {
  std::size_t n = 0;
  for (std::size_t at = 0; (at = text.find(part, at)) != std::string::npos; at += part.size()) ++n;
  return n;
}

// How many lines a file has, and its last one (read line by line).
std::pair<std::size_t, std::string> LinesAndLast(const std::string& path) {
  std::ifstream in(path);
  std::size_t lines = 0;
  std::string line, last;
  while (std::getline(in, line)) {
    ++lines;
    last.swap(line);
  }
  return {lines, last};
}

// The README's memory bounds, each checked under a limit that the
// previous, whole-in-memory versions did not fit in (their peaks, measured
// on 2026-12-20, in each comment).
TEST(ResourceBounds, EvaluateStreamsEveryPredictionToJsonAndCsv) {
  TempDir dir;
  ASSERT_EQ(test::RunCli({"synth", "--format", "fapcsv", "--out", dir / "f.csv", "--per-class", "33334", "--subjects", "50"}).status, 0);
  // 200,004 rows: 180 MB; the JSON built whole first took 905 MB.
  const auto r = Limited("evaluate " + (dir / "f.csv") + " --json " + (dir / "e.json") + " --csv " + (dir / "e.csv"), 600000);
  EXPECT_EQ(r.status, 0) << r.err;
  const std::string json = test::ReadAll(dir / "e.json"), csv = test::ReadAll(dir / "e.csv");
  EXPECT_EQ(Count(json, "{\"fold\":"), 200004u);
  EXPECT_EQ(Count(csv, "\nprediction,"), 200004u);
  EXPECT_EQ(json.substr(json.size() - 3), "\n}\n");
}

TEST(ResourceBounds, TimelineMemoryDoesNotGrowWithTheNumberOfInputs) {
  TempDir dir;
  std::string script;
  for (int k = 0; k < 500; ++k) script += "neutral@" + std::to_string(2 * k) + " joy:strong@" + std::to_string(2 * k + 1) + "\n";
  test::WriteText(dir / "s.txt", script + "neutral@1000\n");
  ASSERT_EQ(test::RunCli({"animate", "--script", dir / "s.txt", "--landmarks", dir / "seq.csv"}).status, 0);  // 25,001 frames
  std::string inputs;
  for (int k = 0; k < 30; ++k) {
    test::fs::create_symlink(dir / "seq.csv", dir / ("in" + std::to_string(k) + ".csv"));
    inputs += " " + (dir / ("in" + std::to_string(k) + ".csv"));
  }
  // 30 inputs on 2 threads in 600 MB; every timeline held to the end took about 33 MB an input (1.1 GB).
  const auto r = Limited("timeline" + inputs + " --threads 2 --out-dir " + (dir / "out"), 600000);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("30 inputs, 750030 frames"), std::string::npos) << r.err;
  const std::string index = test::ReadAll(dir / "out/timelines.csv");
  EXPECT_EQ(Count(index, ",25001,"), 30u) << index.substr(0, 300);
  const std::string last = test::ReadAll(dir / "out/in29.csv");
  EXPECT_EQ(Count(last, "\n"), 25002u);  // the header and every frame
}

TEST(ResourceBounds, AnimateStreamsItsFramesToTheFapFileAndTheLandmarks) {
  TempDir dir;
  std::string script;
  for (int k = 0; k < 2000; ++k) script += "neutral@" + std::to_string(2 * k) + " joy:strong@" + std::to_string(2 * k + 1) + "\n";
  test::WriteText(dir / "s.txt", script + "neutral@4000\n");
  // 100,001 frames in 400 MB; held whole, the landmarks took 6 KB a frame (600 MB).
  const auto r = Limited("animate --script " + (dir / "s.txt") + " -o " + (dir / "a.fap") + " --landmarks " + (dir / "a.csv"), 400000);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("wrote 100001 frames"), std::string::npos) << r.err;
  const auto [lines, last] = LinesAndLast(dir / "a.csv");
  EXPECT_EQ(lines, 100002u);
  EXPECT_EQ(last.rfind("100001, 0, 4000, 1, 1, ", 0), 0u) << last.substr(0, 40);
  const std::string fap = test::ReadAll(dir / "a.fap");
  EXPECT_EQ(fap.rfind("2.1 fapbayes 25 100001\n", 0), 0u) << fap.substr(0, 40);
  EXPECT_EQ(Count(fap, "\n"), 1u + 2u * 100001u);
}

TEST(ResourceBounds, AHugePhotographIsSearchedInBoundedMemoryOrFailsAlone) {
  TempDir dir;
  // A photograph's face on an 81-megapixel canvas (beyond the 64 MP the detector is given).
  const cv::Mat face = cv::imread(test::kRepo + "/data/photos/Tom_Cruise_avp_2014_4.jpg");
  ASSERT_FALSE(face.empty());
  cv::Mat canvas(9000, 9000, CV_8UC3, cv::Scalar(128, 128, 128));
  const double f = 3000.0 / face.cols;
  cv::Mat big;
  cv::resize(face, big, cv::Size(), f, f, cv::INTER_LINEAR);
  big.copyTo(canvas(cv::Rect(3000, 3000, big.cols, big.rows)));
  ASSERT_TRUE(cv::imwrite(dir / "big.jpg", canvas));
  canvas.release();
  const std::string photos = (dir / "big.jpg") + " " + test::kRepo + "/data/photos/2009_004587.jpg";
  // 1.5 GB: upsampled, this picture took 3 GB and more, and the whole batch ended in std::bad_alloc.
  const auto r = Limited("classify --images " + photos + " --threads 1 -o " + (dir / "p.csv"));
  EXPECT_EQ(r.status, 0) << r.err;
  const std::string rows = test::ReadAll(dir / "p.csv");
  EXPECT_EQ(Count(rows, "big.jpg,1,"), 1u) << rows;
  EXPECT_EQ(Count(rows, "2009_004587.jpg,"), 2u) << rows;
  // 500 MB: not even the picture fits; it fails alone, named, and the other photograph is classified.
  const auto tight = Limited("classify --images " + photos + " --threads 1 -o " + (dir / "q.csv"), 500000);
  EXPECT_EQ(tight.status, 1) << tight.err;
  EXPECT_NE(tight.err.find(dir / "big.jpg: out of memory"), std::string::npos) << tight.err;
  EXPECT_EQ(Count(test::ReadAll(dir / "q.csv"), "2009_004587.jpg,"), 2u);
}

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
  const auto [lines, last] = LinesAndLast(dir / "faps.csv");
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

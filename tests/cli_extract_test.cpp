#include <algorithm>
#include <gtest/gtest.h>

#include "landmarks/landmark_io.hpp"
#include "measure/fap_table.hpp"
#include "model/model_io.hpp"
#include "synth/dataset_synth.hpp"
#include "test_util.hpp"

namespace fapbayes {
namespace {

using test::RunCli;
using test::TempDir;
using test::WriteText;

// A manifest of three pairs; the second points at a truncated file.
struct Fixture {
  TempDir dir;
  Fixture() {
    const LandmarkSet n = test::MeanNeutralFace(1.2, 300, 220);
    LandmarkSet e = n;
    e.points(1, 22) -= 6.0;  // FP 4.1 up
    WriteText(dir / "n.pts", FormatPts(n));
    WriteText(dir / "e.pts", FormatPts(e));
    const std::string pts = FormatPts(e);
    WriteText(dir / "cut.pts", pts.substr(0, pts.find("\n", 200) + 1));  // cut after a whole line
    WriteText(dir / "m.csv",
              "subject,emotion,intensity,gender,neutral,expressive,id\n"
              "s1,surprise,strong,female,n.pts,e.pts,one\n"
              "s2,joy,mild,male,n.pts,cut.pts,two\n"
              "s3,,,,n.pts,e.pts,three\n");
  }
};

TEST(CliExtract, WritesOneRowPerSampleWithThe33FapColumns) {
  Fixture f;
  const auto r = RunCli({"extract", f.dir / "m.csv", "-o", f.dir / "out.csv"});
  EXPECT_EQ(r.status, 1);  // one sample failed
  EXPECT_NE(r.err.find(f.dir / "cut.pts:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("truncated"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("1 of 3 samples failed"), std::string::npos) << r.err;
  FapTableReader table(f.dir / "out.csv");
  EXPECT_EQ(table.faps(), Table1Faps());
  FapRow row;
  ASSERT_TRUE(table.Next(row));
  EXPECT_EQ(row.id, "one");
  EXPECT_EQ(row.emotion, Emotion::kSurprise);
  EXPECT_EQ(row.gender, Gender::kFemale);
  EXPECT_NEAR(row.values[15], 6.0 / (1.2 * 72.8813 / 1024), 1e-6);  // f31 = k / ENS; ENS0 = y(33) - mean y of points 36..47 = 72.8813 in data/neutral-face.csv (ES0 = 100)
  EXPECT_NEAR(row.values.cwiseAbs().sum(), std::abs(row.values[15]), 1e-6);
  ASSERT_TRUE(table.Next(row));
  EXPECT_EQ(row.id, "three");
  EXPECT_FALSE(row.emotion.has_value());
  EXPECT_FALSE(table.Next(row));
  const std::string header = test::ReadAll(f.dir / "out.csv").substr(0, 120);
  EXPECT_EQ(header.rfind("id,subject,emotion,intensity,gender,reference,f3_open_jaw,f4_lower_t_midlip,", 0), 0u) << header;
}

TEST(CliExtract, StrictStopsAtTheFirstBadSampleAndLeavesNoOutputFile) {
  Fixture f;
  const auto r = RunCli({"extract", f.dir / "m.csv", "--strict", "-o", f.dir / "out.csv"});
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find(f.dir / "cut.pts:"), std::string::npos) << r.err;
  EXPECT_FALSE(test::fs::exists(f.dir / "out.csv"));
  for (const auto& entry : test::fs::directory_iterator(f.dir.path())) {
    EXPECT_EQ(entry.path().string().find(".tmp"), std::string::npos) << "left behind: " << entry.path();
  }
}

TEST(CliExtract, PairToJsonLines) {
  Fixture f;
  const auto r = RunCli({"extract", "--neutral", f.dir / "n.pts", "--expressive", f.dir / "e.pts", "--format", "jsonl", "--emotion", "fear"});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out.rfind("{\"id\":\"pair\",\"subject\":\"unknown\",\"emotion\":\"fear\",\"intensity\":\"unknown\"", 0), 0u) << r.out;
  EXPECT_NE(r.out.find("\"f31_raise_l_i_eyebrow\":" + FormatNumber(6.0 / (1.2 * 72.8813 / 1024)).substr(0, 6)), std::string::npos) << r.out;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1);
}

TEST(CliExtract, UsageErrorsExitWith2) {
  Fixture f;
  EXPECT_EQ(RunCli({"extract"}).status, 2);
  EXPECT_EQ(RunCli({"extract", f.dir / "m.csv", "--format", "xml"}).status, 2);
  EXPECT_EQ(RunCli({"extract", "--neutral", f.dir / "n.pts"}).status, 2);
  EXPECT_EQ(RunCli({"extract", f.dir / "m.csv", "--bogus"}).status, 2);
  EXPECT_EQ(RunCli({"nosuchcommand"}).status, 2);
  const auto threads = RunCli({"extract", f.dir / "m.csv", "--threads", "-2"});
  EXPECT_EQ(threads.status, 2);
  EXPECT_NE(threads.err.find("--threads: expected 0 (every core) or a positive number, found -2"), std::string::npos) << threads.err;
  EXPECT_EQ(threads.out, "");  // refused before any output
  // The same rows whatever the number of threads.
  const auto one = RunCli({"extract", f.dir / "m.csv", "--threads", "1"}), two = RunCli({"extract", f.dir / "m.csv", "--threads", "2"});
  EXPECT_EQ(one.status, two.status);
  EXPECT_EQ(one.out, two.out);
  EXPECT_FALSE(one.out.empty());
  const auto help = RunCli({"extract", "--help"});
  EXPECT_EQ(help.status, 0);
  EXPECT_NE(help.out.find("Reads neutral/expressive landmark pairs"), std::string::npos);
}

TEST(CliExtract, MissingInputsNameTheFile) {
  Fixture f;
  const auto r = RunCli({"extract", f.dir / "nothere.csv"});
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("fapbayes extract: " + f.dir / "nothere.csv"), std::string::npos) << r.err;
}

TEST(CliExtract, TheExecutableRunsEndToEnd) {
  Fixture f;
  const auto r = test::RunBinary("extract " + f.dir / "m.csv");
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 3);  // header + the two good samples
  EXPECT_NE(r.err.find("cut.pts"), std::string::npos);
}

}  // namespace
}  // namespace fapbayes

namespace fapbayes {
namespace {

using test::RunCli;
using test::TempDir;
using test::WriteText;

// A CK+ tree of synthetic sequences whose FAPs are known: extract gives
// them back, one row per sequence (an unlabelled one too, its emotion
// empty, as classify reads it).
TEST(CliExtract, ReadsACkplusTreeAndMeasuresTheKnownFaps) {
  TempDir dir;
  const Model m = ReadModel(std::string(FAPBAYES_SOURCE_DIR) + "/models/ckplus-strong.json");
  SynthOptions o;
  o.per_class = 1;
  o.subjects = 1;
  o.pose = true;
  std::vector<SynthSample> samples;
  GenerateSamples(m, ReadNeutralFace(std::string(FAPBAYES_SOURCE_DIR) + "/data/neutral-face.csv"), o, "ck",
                  [&](const SynthSample& s) { samples.push_back(s); });
  ASSERT_EQ(samples.size(), 6u);
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const std::string subject = "S" + std::to_string(100 + k), seq = "001", stem = subject + "_" + seq + "_0000000";
    const std::string base = "Landmarks/" + subject + "/" + seq + "/" + stem;
    WriteText(dir / (base + "1_landmarks.txt"), FormatCkplus(samples[k].neutral));
    WriteText(dir / (base + "2_landmarks.txt"), FormatCkplus(samples[k].neutral));
    WriteText(dir / (base + "3_landmarks.txt"), FormatCkplus(samples[k].expressive));
    const int code = Emotions()[static_cast<std::size_t>(samples[k].emotion)].ckplus_code;
    WriteText(dir / ("Emotion/" + subject + "/" + seq + "/" + stem + "3_emotion.txt"), "   " + std::to_string(code) + ".0000000e+00\n");
  }
  WriteText(dir / "Landmarks/S200/002/S200_002_00000001_landmarks.txt", FormatCkplus(samples[0].neutral));  // no emotion file
  WriteText(dir / "Landmarks/S200/002/S200_002_00000002_landmarks.txt", FormatCkplus(samples[0].neutral));
  const auto r = RunCli({"extract", dir.path().string(), "-o", dir / "faps.csv"});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err.find("skipped"), std::string::npos) << r.err;
  FapTableReader table(dir / "faps.csv");
  FapRow row;
  std::size_t k = 0;
  while (table.Next(row)) {
    if (k == samples.size()) {  // the unlabelled sequence, last
      EXPECT_EQ(row.id, "S200_002");
      EXPECT_FALSE(row.emotion);
      EXPECT_LT(row.values.cwiseAbs().maxCoeff(), 1e-5);  // neutral against neutral
      ++k;
      continue;
    }
    ASSERT_LT(k, samples.size());
    EXPECT_EQ(row.id, "S" + std::to_string(100 + k) + "_001");
    EXPECT_EQ(row.emotion, samples[k].emotion);
    EXPECT_EQ(row.intensity, Intensity::kStrong);
    EXPECT_LT((row.values - samples[k].faps).cwiseAbs().maxCoeff(), 1e-5);  // CK+ text keeps every digit
    ++k;
  }
  EXPECT_EQ(k, 7u);
  // classify needs no label: the unlabelled sequence is classified too, its true emotion empty.
  const auto c = RunCli({"classify", dir.path().string(), "--format", "csv"});
  EXPECT_EQ(c.status, 0) << c.err;
  EXPECT_EQ(std::count(c.out.begin(), c.out.end(), '\n'), 8) << c.out;  // header, 6 labelled, 1 unlabelled
  EXPECT_NE(c.out.find("\nS200_002,,"), std::string::npos) << c.out;
  EXPECT_EQ(c.err.find("skipped"), std::string::npos) << c.err;
}

}  // namespace
}  // namespace fapbayes

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "model/model_io.hpp"
#include "synth/animation.hpp"
#include "synth/fap_file.hpp"
#include "test_util.hpp"

namespace fapbayes {
namespace {

using test::ExpectInputError;
using test::TempDir;

const std::string kRepo = FAPBAYES_SOURCE_DIR;

// The fixture copy in tests/data: no ../shared needed.
TEST(FapFile, ReadsTheShippedXfaceJoyFixture) {
  const FapAnimation joy = ReadFapFile(kRepo + "/tests/data/xface-fap/joy.fap");
  EXPECT_EQ(joy.version, "2.1");
  EXPECT_EQ(joy.fps, 25);
  ASSERT_EQ(joy.frames.size(), 108u);
  // The apex (frame 75), as mpeg4-facts.md section 6 lists it.
  const FapFrame& f = joy.frames[75];
  EXPECT_EQ(std::count(f.mask.begin(), f.mask.end(), true), 42);
  EXPECT_EQ(f.values[3 - 1], 227);
  EXPECT_EQ(f.values[12 - 1], 150);
  EXPECT_EQ(f.values[59 - 1], 150);
}

TEST(FapFile, ReadsTheFourXfaceFiles) {
  FAPBAYES_REQUIRE_SHARED(shared);
  for (const auto& [name, frames] : std::vector<std::pair<std::string, std::size_t>>{{"anger", 108}, {"disgust", 107}, {"fear", 107}, {"joy", 108}}) {
    const FapAnimation a = ReadFapFile(shared + "/data/xface-fap/" + name + ".fap");
    EXPECT_EQ(a.version, "2.1");
    EXPECT_EQ(a.fps, 25);
    EXPECT_EQ(a.frames.size(), frames) << name;
    EXPECT_EQ(a.frames.back().number, static_cast<long long>(frames - 1));
  }
  // The apex of joy (frame 75), as mpeg4-facts.md section 6 lists it.
  const FapAnimation joy = ReadFapFile(shared + "/data/xface-fap/joy.fap");
  const FapFrame& f = joy.frames[75];
  EXPECT_EQ(f.number, 75);
  EXPECT_EQ(std::count(f.mask.begin(), f.mask.end(), true), 42);
  EXPECT_EQ(f.values[3 - 1], 227);
  EXPECT_EQ(f.values[4 - 1], -91);
  EXPECT_EQ(f.values[5 - 1], -327);
  EXPECT_EQ(f.values[12 - 1], 150);
  EXPECT_EQ(f.values[41 - 1], 148);
  EXPECT_EQ(f.values[59 - 1], 150);
  // Written again and read back: the same frames.
  const FapAnimation again = ParseFapFile(FormatFapFile(joy), "again");
  ASSERT_EQ(again.frames.size(), joy.frames.size());
  for (std::size_t k = 0; k < joy.frames.size(); ++k) {
    EXPECT_EQ(again.frames[k].mask, joy.frames[k].mask);
    EXPECT_EQ(again.frames[k].values, joy.frames[k].values);
  }
}

const char* kSmall =
    "# two frames\r\n2.1 test 25 2 \r\n"
    "0 0 1 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 1 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 \r\n"
    "0 10 -20 \r\n"
    "0 0 1 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 1 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 \r\n"
    "1 11 -21 \r\n";

TEST(FapFile, MalformedFilesNameTheLine) {
  const std::string good = kSmall;
  EXPECT_EQ(ParseFapFile(good, "s.fap").frames[1].values[30], -21);
  std::string s = good;
  ExpectInputError([&] { ParseFapFile(s.replace(s.find("0 0 1 0"), 8, "0 0 1 "), "s.fap"); }, {"s.fap:3:", "68 flags, found 67"});
  s = good;
  ExpectInputError([&] { ParseFapFile(s.replace(s.find("0 10 -20"), 8, "0 10"), "s.fap"); }, {"s.fap:4:", "expected 3 values", "found 2"});
  s = good;
  ExpectInputError([&] { ParseFapFile(s.replace(s.find("1 11 -21"), 8, "0 11 -21"), "s.fap"); }, {"s.fap:6:", "out of order"});
  s = good;
  ExpectInputError([&] { ParseFapFile(s.replace(s.find("test 25 2"), 9, "test 25 3"), "s.fap"); }, {"s.fap:", "truncated"});
  s = good;
  ExpectInputError([&] { ParseFapFile(s.replace(s.find("0 10 -20"), 8, "0 1x -20"), "s.fap"); }, {"s.fap:4:", "\"1x\""});
  ExpectInputError([&] { ParseFapFile("2.1 a b\n", "h.fap"); }, {"h.fap:1:", "4 fields"});
  s = good;
  ExpectInputError([&] { ParseFapFile(s.replace(s.find("0 0 1 0"), 7, "0 0 2 0"), "s.fap"); }, {"s.fap:3:", "0 or 1"});
}

TEST(Animation, ScriptErrorsNameTheKeyFrame) {
  const auto keys = ParseScript("neutral@0 joy:strong@1.0 surprise:mild@2.5 neutral@4", "--script");
  ASSERT_EQ(keys.size(), 4u);
  EXPECT_EQ(keys[1].emotion, Emotion::kJoy);
  EXPECT_EQ(keys[2].intensity, Intensity::kMild);
  EXPECT_FALSE(keys[3].emotion.has_value());
  ExpectInputError([] { ParseScript("neutral@0 rage@1", "k"); }, {"k: key frame 2 \"rage@1\"", "expected an emotion (anger, disgust, fear, joy, sadness, surprise, neutral)"});
  ExpectInputError([] { ParseScript("neutral@0 joy:loud@1", "k"); }, {"key frame 2", "mild or strong"});
  ExpectInputError([] { ParseScript("neutral@0 joy@2 fear@1", "k"); }, {"key frame 3", "times must increase"});
  ExpectInputError([] { ParseScript("neutral@0 joy@x", "k"); }, {"time in seconds"});
  ExpectInputError([] { ParseScript("# keys\nneutral@0\njoy", "keys.txt"); }, {"keys.txt:3:", "no '@'"});
}

TEST(Animation, SigmoidTransitionsStartAndEndAtTheKeyValues) {
  const Sigmoid s{8.0, 0.0};
  EXPECT_EQ(s(0.0), 0.0);
  EXPECT_EQ(s(1.0), 1.0);
  EXPECT_NEAR(s(0.5), 0.5, 1e-12);
  double previous = -1;
  for (int k = 0; k <= 100; ++k) {
    const double v = s(k / 100.0);
    EXPECT_GT(v, previous);
    previous = v;
  }
  EXPECT_LT(s(0.1), 0.1);  // slow near the key positions, fast in between
  EXPECT_GT((Sigmoid{8.0, 0.5}(0.5)), 0.5);  // the delay moves the steepest point earlier

  const Model m = ReadModel(kRepo + "/models/ckplus-strong.json");
  const auto keys = ParseScript("neutral@0 joy@1 surprise@2.5 neutral@4", "k");
  const Animation a = Animate(m, keys, {}, "ck");
  EXPECT_EQ(a.values.rows(), 101);
  const auto& joy = *m.FindCell({Emotion::kJoy, CellGender::kMixt, Intensity::kStrong});
  const auto& surprise = *m.FindCell({Emotion::kSurprise, CellGender::kMixt, Intensity::kStrong});
  for (int f = 0; f < m.num_faps(); ++f) {
    EXPECT_EQ(a.values(0, f), 0.0);
    EXPECT_NEAR(a.values(25, f), joy[static_cast<std::size_t>(f)]->mean, 1e-9);
    // t = 2.48 s, just before the key at 2.5 s: the sigmoid is flat near the key.
    const double jump = std::abs(surprise[static_cast<std::size_t>(f)]->mean - joy[static_cast<std::size_t>(f)]->mean);
    EXPECT_NEAR(a.values(62, f), surprise[static_cast<std::size_t>(f)]->mean, 0.01 * jump + 1e-9);
    EXPECT_NEAR(a.values(100, f), 0.0, 1e-9);
  }
  // Halfway through joy -> surprise (t = 1.75 s, frame 43.75): between the two, and symmetric.
  const double mid = (a.values(43, 12) + a.values(44, 12)) / 2;
  EXPECT_NEAR(mid, (joy[12]->mean + surprise[12]->mean) / 2, 0.1 * std::abs(joy[12]->mean - surprise[12]->mean));
}

TEST(CliAnimate, WritesAFapFileThatReadsBackAndAPlot) {
  TempDir dir;
  const auto r = test::RunCli({"animate", "neutral@0", "joy:strong@1.0", "surprise@2.5", "neutral@4", "-o", dir / "a.fap", "--plot", dir / "a.png", "--name", "demo"});
  ASSERT_EQ(r.status, 0) << r.err;
  const FapAnimation a = ReadFapFile(dir / "a.fap");
  EXPECT_EQ(a.name, "demo");
  EXPECT_EQ(a.frames.size(), 101u);
  EXPECT_EQ(std::count(a.frames[0].mask.begin(), a.frames[0].mask.end(), true), 33);
  const Model m = ReadModel(kRepo + "/models/ckplus.json");  // the default
  const auto& joy = *m.FindCell({Emotion::kJoy, CellGender::kMixt, Intensity::kStrong});
  EXPECT_EQ(a.frames[25].values[12 - 1], std::round(joy[static_cast<std::size_t>(m.Column(12))]->mean));
  const cv::Mat png = cv::imread(dir / "a.png");
  ASSERT_FALSE(png.empty());
  EXPECT_EQ(png.cols, 1400);
  EXPECT_EQ(png.rows, 800);
  cv::Scalar mean, sd;
  cv::meanStdDev(png, mean, sd);
  EXPECT_GT(sd[0], 10.0);  // not blank
  EXPECT_EQ(test::RunCli({"animate", "neutral@0", "joy@1", "-o", dir / "b.fap", "--model", kRepo + "/models/paper-table2.json"}).status, 0);
  const auto bad = test::RunCli({"animate", "neutral@0", "anger:mild@1", "-o", dir / "c.fap", "--model", kRepo + "/models/ckplus-strong.json"});
  EXPECT_EQ(bad.status, 1);
  EXPECT_NE(bad.err.find("no cell for anger at intensity mild"), std::string::npos) << bad.err;
  EXPECT_FALSE(test::fs::exists(dir / "c.fap"));
  EXPECT_EQ(test::RunCli({"animate", "neutral@0", "joy@0", "-o", dir / "d.fap"}).status, 2);  // key frames not in time order: a usage error
  EXPECT_EQ(test::RunCli({"animate", "neutral@0", "joy@1"}).status, 2);
}

}  // namespace
}  // namespace fapbayes

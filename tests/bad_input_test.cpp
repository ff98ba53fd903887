// The bad-input corpus (tests/bad-inputs/) through the CLI: for every class
// of bad input, the exit status, an error that names the file (and the line
// where there is one), no partial output file, and the good samples of a
// mixed batch all in the output.
#include <gtest/gtest.h>

#include "measure/fap_table.hpp"
#include "synth/fap_file.hpp"
#include "test_util.hpp"

namespace fapbayes {
namespace {

using test::RunCli;
using test::TempDir;

const std::string kBad = std::string(FAPBAYES_SOURCE_DIR) + "/tests/bad-inputs/";
const std::string kModels = std::string(FAPBAYES_SOURCE_DIR) + "/models/";

struct Case {
  std::string name;
  std::vector<std::string> args;  // "OUT" is replaced by an output path
  int status;
  std::vector<std::string> expected;  // in stderr
};

void ExpectNoFiles(const TempDir& dir) {
  for (const auto& e : test::fs::directory_iterator(dir.path())) ADD_FAILURE() << "left behind: " << e.path();
}

void RunCase(const Case& c) {
  TempDir dir;
  std::vector<std::string> args;
  for (const auto& a : c.args) args.push_back(a == "OUT" ? dir / "out" : a);
  const auto r = RunCli(args);
  EXPECT_EQ(r.status, c.status) << c.name << "\n" << r.err;
  for (const auto& e : c.expected) EXPECT_NE(r.err.find(e), std::string::npos) << c.name << ": expected \"" << e << "\" in\n" << r.err;
  ExpectNoFiles(dir);
}

std::vector<std::string> Pair(const std::string& neutral, const std::string& expressive) {
  return {"extract", "--strict", "-o", "OUT", "--neutral", kBad + "landmarks/" + neutral, "--expressive", kBad + "landmarks/" + expressive};
}

TEST(BadInputCorpus, LandmarkFiles) {
  const std::vector<Case> cases = {
      {"wrong count", Pair("good-neutral.txt", "wrong-count.txt"), 1, {"wrong-count.txt:67: expected 68 points, found 67"}},
      {"too many", Pair("good-neutral.txt", "too-many.txt"), 1, {"too-many.txt:69: expected 68 points, found more"}},
      {"NaN", Pair("nan.txt", "good-expressive.txt"), 1, {"nan.txt:10: expected an x coordinate (a finite number), found \"nan\""}},
      {"Inf", Pair("good-neutral.txt", "inf.txt"), 1, {"inf.txt:21: expected a y coordinate (a finite number), found \"inf\""}},
      {"non-number", Pair("good-neutral.txt", "non-number.txt"), 1, {"non-number.txt:5: expected a y coordinate, found \"abc\""}},
      {"empty", Pair("empty.txt", "good-expressive.txt"), 1, {"empty.txt: empty file"}},
      {"garbage", Pair("good-neutral.txt", "garbage.pts"), 1, {"garbage.pts:1: expected text, found binary data"}},
      {"truncated", Pair("good-neutral.txt", "truncated.pts"), 1, {"truncated.pts:", "truncated"}},
      {"wrong type", Pair("good-neutral.txt", "wrong-type.pts"), 1, {"wrong-type.pts:1: unrecognised landmark file"}},
      {"unknown format", Pair("unknown-format.txt", "good-expressive.txt"), 1, {"unknown-format.txt:1: unrecognised landmark file"}},
      {"missing file", Pair("good-neutral.txt", "nothing-here.txt"), 1, {"nothing-here.txt: no such file"}},
      {"degenerate face", Pair("closed-eyes.txt", "good-expressive.txt"), 1, {"closed-eyes.txt: sample pair: degenerate neutral face: IRISD0"}},
  };
  for (const auto& c : cases) RunCase(c);
}

TEST(BadInputCorpus, Manifests) {
  const std::string m = kBad + "manifests/";
  const std::vector<Case> cases = {
      {"missing columns", {"extract", m + "missing-columns.csv", "-o", "OUT"}, 1, {"missing-columns.csv:1: expected manifest columns", "missing: intensity, gender, expressive"}},
      {"unknown label", {"extract", m + "unknown-label.csv", "--strict", "-o", "OUT"}, 1, {"unknown-label.csv:2: expected an emotion", "\"rage\""}},
      {"missing file", {"extract", m + "missing-file.csv", "--strict", "-o", "OUT"}, 1, {"no-such-file.txt: no such file (sample no-such-file, listed at", "missing-file.csv:2)"}},
      {"degenerate", {"extract", m + "degenerate.csv", "--strict", "-o", "OUT"}, 1, {"closed-eyes.txt: sample", "degenerate neutral face"}},
      {"no such manifest", {"classify", m + "none.csv", "-o", "OUT"}, 1, {"none.csv: no such file or directory"}},
  };
  for (const auto& c : cases) RunCase(c);
}

TEST(BadInputCorpus, MixedBatchKeepsEveryGoodSample) {
  TempDir dir;
  const auto r = RunCli({"extract", kBad + "manifests/mixed.csv", "-o", dir / "faps.csv"});
  EXPECT_EQ(r.status, 1);
  for (const std::string& e : std::vector<std::string>{"wrong-count.txt:67:", "nan.txt:10:", "garbage.pts:1:", "closed-eyes.txt: sample bad-degenerate:", "4 of 7 samples failed"}) {
    EXPECT_NE(r.err.find(e), std::string::npos) << e << "\n" << r.err;
  }
  FapTableReader table(dir / "faps.csv");
  FapRow row;
  std::vector<std::string> ids;
  while (table.Next(row)) ids.push_back(row.id);
  EXPECT_EQ(ids, (std::vector<std::string>{"good1", "good2", "good3"}));
  const auto c = RunCli({"classify", kBad + "manifests/mixed.csv", "--format", "csv"});
  EXPECT_EQ(c.status, 1);
  EXPECT_EQ(std::count(c.out.begin(), c.out.end(), '\n'), 4);  // header + the three good pairs
}

TEST(BadInputCorpus, ModelFiles) {
  const std::string m = kBad + "models/";
  const std::string data = std::string(FAPBAYES_SOURCE_DIR) + "/data/synthetic-ckplus/synthetic-manifest.csv";
  const auto classify = [&](const std::string& model) { return std::vector<std::string>{"classify", data, "--model", m + model, "-o", "OUT"}; };
  const std::vector<Case> cases = {
      {"truncated", classify("truncated.json"), 1, {"truncated.json:", "truncated or malformed"}},
      {"unknown version", classify("unknown-version.json"), 1, {"unknown-version.json: version: expected version 1", "found 99"}},
      {"NaN", classify("nan.json"), 1, {"nan.json:", "malformed"}},
      {"negative sd", classify("negative-sd.json"), 1, {"negative-sd.json: cells[0].stats.f3_open_jaw.sd: expected a number >= 0"}},
      {"unknown emotion", classify("unknown-emotion.json"), 1, {"unknown-emotion.json: cells[0].emotion:", "\"contempt\""}},
      {"unknown FAP", classify("unknown-fap.json"), 1, {"unknown-fap.json: cells[0].stats.f3_open_mouth:"}},
      {"merge", {"model", "merge", m + "truncated.json", kModels + "ckplus-strong.json", "-o", "OUT"}, 1, {"truncated.json:"}},
      {"synth", {"synth", "--model", m + "negative-sd.json", "--out", "OUT"}, 1, {"negative-sd.json: cells[0]"}},
  };
  for (const auto& c : cases) RunCase(c);
}

TEST(BadInputCorpus, FapFilesAndScripts) {
  TempDir dir;
  // .fap files: read through the library (no command reads them yet).
  const std::vector<std::pair<std::string, std::string>> faps = {
      {"wrong-mask.fap", "wrong-mask.fap:2: expected a mask of 68 flags, found 67"},
      {"few-values.fap", "few-values.fap:3: expected 2 values"},
      {"out-of-order.fap", "out-of-order.fap:5: frame number 0 out of order"},
  };
  for (const auto& [file, message] : faps) test::ExpectInputError([&] { ReadFapFile(kBad + "fap/" + file); }, {message});
  const std::vector<Case> cases = {
      {"unknown emotion", {"animate", "--script", kBad + "scripts/unknown-emotion.txt", "-o", "OUT"}, 1, {"unknown-emotion.txt:2: key frame 2 \"rage@1\""}},
      {"not increasing", {"animate", "--script", kBad + "scripts/not-increasing.txt", "-o", "OUT"}, 1, {"not-increasing.txt:3: key frame 3", "times must increase"}},
      {"bad intensity", {"animate", "--script", kBad + "scripts/bad-intensity.txt", "-o", "OUT"}, 1, {"bad-intensity.txt:1: key frame 2", "mild or strong"}},
  };
  for (const auto& c : cases) RunCase(c);
}

TEST(BadInputCorpus, ImpossibleOptions) {
  const std::string data = std::string(FAPBAYES_SOURCE_DIR) + "/data/synthetic-ckplus/synthetic-manifest.csv";
  const std::vector<Case> cases = {
      {"folds 1", {"evaluate", data, "--folds", "1"}, 2, {"--folds must be at least 2"}},
      {"repeats 0", {"evaluate", data, "--repeats", "0", "--json", "OUT"}, 2, {"--repeats must be from 1 to 1000"}},
      {"per-class 0", {"synth", "--out", "OUT", "--per-class", "0"}, 2, {"--per-class must be at least 1"}},
      {"negative noise", {"synth", "--out", "OUT", "--noise", "-1"}, 2, {"--noise"}},
      {"fps", {"animate", "neutral@0", "joy@1", "--fps", "-3", "-o", "OUT"}, 2, {"--fps"}},
      {"slope", {"animate", "neutral@0", "joy@1", "--slope", "0", "-o", "OUT"}, 2, {"--slope"}},
      {"upsample", {"detect", data, "--upsample", "9", "-o", "OUT"}, 2, {"--upsample"}},
      {"format", {"extract", data, "--format", "xml", "-o", "OUT"}, 2, {"--format: unknown FAP table format \"xml\""}},
      {"measurement", {"extract", data, "--measurement", "magic", "-o", "OUT"}, 2, {"unknown measurement \"magic\""}},
      {"not a number", {"evaluate", data, "--folds", "ten"}, 2, {"folds"}},
      {"pair and dataset", {"extract", data, "--neutral", data, "-o", "OUT"}, 2, {"not both"}},
  };
  for (const auto& c : cases) RunCase(c);
}

}  // namespace
}  // namespace fapbayes

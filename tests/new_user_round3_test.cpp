// The new user's third round (issue 28), beyond data loss (data_loss_test.cpp):
// protocols named as run, options that would change nothing refused,
// degenerate models warned of, inputs from pipes, byte-order marks, JSON
// lines, rows with nothing or absurd values, wording and alignment. Each
// test fails on the code before these fixes.
#include <sys/stat.h>

#include <algorithm>
#include <filesystem>
#include <functional>
#include <sstream>

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <opencv2/imgcodecs.hpp>

#include "core/text.hpp"
#include "landmarks/landmark_io.hpp"
#include "plot/plot.hpp"
#include "test_util.hpp"

namespace fapbayes {
namespace {

namespace fs = std::filesystem;
using namespace test;  // TempDir, RunCli, ReadAll, kManifest, Contains, ...

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  for (std::string l; std::getline(ss, l);) out.push_back(l);
  return out;
}

// The FAP table of the shipped pairs, as extract writes it.
std::string FapTable(const TempDir& dir) {
  const auto r = RunCli({"extract", kManifest, "-o", dir / "x.csv"});
  EXPECT_EQ(r.status, 0) << r.err;
  return ReadAll(dir / "x.csv");
}

// `table` with field `column` (0-based) of data row `row` (1-based) replaced by `value`.
std::string WithField(const std::string& table, std::size_t row, std::size_t column, const std::string& value) {
  std::vector<std::string> lines = Lines(table);
  std::vector<std::string> f;
  std::stringstream ss(lines.at(row));
  for (std::string t; std::getline(ss, t, ',');) f.push_back(t);
  f.at(column) = value;
  std::string joined;
  for (std::size_t k = 0; k < f.size(); ++k) joined += (k ? "," : "") + f[k];
  lines[row] = joined;
  std::string out;
  for (const auto& l : lines) out += l + "\n";
  return out;
}

TEST(NewUserRound3, EvaluateNamesTheProtocolItRan) {
  TempDir dir;
  // 8 subjects for 10 folds: the folds are one subject each, and every output says so.
  const auto r = RunCli({"evaluate", kManifest, "--json", dir / "r.json"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(Contains(Lines(r.out).front(), "leave-one-subject-out")) << Lines(r.out).front();
  EXPECT_FALSE(Contains(Lines(r.out).front(), "10-fold")) << Lines(r.out).front();
  EXPECT_TRUE(Contains(ReadAll(dir / "r.json"), "leave-one-subject-out cross-validation (8 subjects"));
  // With enough subjects the k folds are named.
  const auto three = RunCli({"evaluate", kManifest, "--folds", "3"});
  EXPECT_TRUE(Contains(Lines(three.out).front(), "3-fold cross-validation")) << Lines(three.out).front();
}

TEST(NewUserRound3, OptionsThatWouldChangeNothingAreRefused) {
  TempDir dir;
  FapTable(dir);
  ASSERT_EQ(RunCli({"animate", "neutral@0", "joy:strong@1", "-o", dir / "a.fap", "--landmarks", dir / "s.csv"}).status, 0);
  const std::vector<std::vector<std::string>> refused = {
      {"evaluate", kManifest, "--per-class", "5"},
      {"evaluate", kManifest, "--noise", "1"},
      {"evaluate", kManifest, "--pose"},
      {"evaluate", kManifest, "--no-train", "--model", kModel, "--seed", "5"},
      {"evaluate", kManifest, "--loso", "--repeats", "3"},
      {"synth", "--format", "fapcsv", "--out", dir / "f.csv", "--noise", "2"},
      {"synth", "--format", "fapcsv", "--out", dir / "f.csv", "--pose"},
      {"synth", "--format", "fapcsv", "--out", dir / "f.csv", "--face-size", "50"},
      {"animate", "neutral@0", "joy@1", "-o", dir / "b.fap", "--noise", "3"},
      {"animate", "neutral@0", "joy@1", "-o", dir / "b.fap", "--no-motion"},
      {"animate", "neutral@0", "joy@1", "-o", dir / "b.fap", "--seed", "7"},
      {"timeline", dir / "s.csv", "--frames", "10"},
      {"timeline", dir / "s.csv", "--redetect", "5"},
      {"timeline", dir / "s.csv", "--faces", "all"},
      {"timeline", dir / "s.csv", "--upsample", "2"},
      {"model", "show", kModel, "-o", dir / "o.json"},
      {"model", "merge", kModel, kRepo + "/models/ckplus-strong.json", "-o", dir / "m.json", "--reference", "mean-neutral"},
      {"model", "import", kRepo + "/models/ckplus.json", "-o", dir / "i.json", "--min-correlation", "0.3"},
      {"classify", dir / "x.csv", "--format", "table", "--precision", "3"},
  };
  for (const auto& argv : refused) {
    const auto r = RunCli(argv);
    std::string line;
    for (const auto& a : argv) line += a + " ";
    EXPECT_EQ(r.status, 2) << line << "\n" << r.err;
  }
  EXPECT_FALSE(fs::exists(dir / "o.json"));
  EXPECT_FALSE(fs::exists(dir / "f.csv"));
  // The same options where they do something are fine.
  EXPECT_EQ(RunCli({"animate", "neutral@0", "joy@1", "-o", dir / "b.fap", "--sample", "--seed", "7"}).status, 0);
  // A model whose standard deviations have no counts cannot give maximum-likelihood variances (as trained priors).
  const auto ml = RunCli({"classify", dir / "x.csv", "--model", kRepo + "/models/paper-table2.json", "--variance", "ml", "--covariance", "diagonal"});
  EXPECT_EQ(ml.status, 1) << ml.err;
  EXPECT_TRUE(Contains(ml.err, "maximum-likelihood variance")) << ml.err;
}

TEST(NewUserRound3, AFoldFileThatSplitsASubjectIsRefused) {
  TempDir dir;
  ASSERT_EQ(RunCli({"evaluate", kManifest, "--folds", "4", "--folds-out", dir / "folds.csv"}).status, 0);
  const std::vector<std::string> rows = Lines(ReadAll(dir / "folds.csv"));
  ASSERT_EQ(rows.front(), "id,subject,fold");
  // Move the first row of a subject to another fold.
  const std::string first = rows[1];
  const std::string fold = first.substr(first.rfind(',') + 1);
  std::string leak = rows.front() + "\n" + first.substr(0, first.rfind(',') + 1) + (fold == "1" ? "2" : "1") + "\n";
  for (std::size_t k = 2; k < rows.size(); ++k) leak += rows[k] + "\n";
  WriteText(dir / "leak.csv", leak);
  const auto r = RunCli({"evaluate", kManifest, "--folds-in", dir / "leak.csv"});
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_TRUE(Contains(r.err, "is in two folds")) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  // The file as written is fine.
  EXPECT_EQ(RunCli({"evaluate", kManifest, "--folds-in", dir / "folds.csv"}).status, 0);
}

TEST(NewUserRound3, ModelsThatCannotBeRightAreWarnedOf) {
  TempDir dir;
  const std::string table = FapTable(dir);
  std::string anger = Lines(table).front() + "\n";
  for (const auto& l : Lines(table)) {
    if (Contains(l, ",anger,")) anger += l + "\n";
  }
  WriteText(dir / "anger.csv", anger);
  const auto train = RunCli({"train", dir / "anger.csv", "-o", dir / "anger.json"});
  EXPECT_EQ(train.status, 0) << train.err;
  EXPECT_TRUE(Contains(train.err, "knows one emotion only (anger)")) << train.err;
  // paper-table2.json knows joy and surprise: 32 of the 48 labelled samples can never be right.
  const auto c = RunCli({"classify", dir / "x.csv", "--model", kRepo + "/models/paper-table2.json", "--covariance", "diagonal"});
  EXPECT_TRUE(Contains(c.err, "32 labelled samples")) << c.err;
  EXPECT_TRUE(Contains(c.err, "cannot predict")) << c.err;
  const auto fixed = RunCli({"evaluate", dir / "x.csv", "--no-train", "--model", kRepo + "/models/paper-table2.json", "--covariance", "diagonal"});
  EXPECT_TRUE(Contains(fixed.err, "32 labelled samples")) << fixed.err;
  // An explicit --measurement the model was not made with: a usage error.
  EXPECT_EQ(RunCli({"classify", kManifest, "--measurement", "no-rigid"}).status, 2);
  const auto fine = RunCli({"classify", dir / "x.csv"});
  EXPECT_FALSE(Contains(fine.err, "cannot predict")) << fine.err;
}

TEST(NewUserRound3, AnimateRefusesWhatItCannotWriteTruly) {
  TempDir dir;
  const auto mean = RunCli({"animate", "neutral@0", "joy@1", "--model", kRepo + "/models/ckplus-mean-neutral.json", "-o", dir / "a.fap"});
  EXPECT_EQ(mean.status, 2) << mean.err;
  EXPECT_TRUE(Contains(mean.err, "mean-neutral")) << mean.err;
  const auto same = RunCli({"animate", "neutral@0", "joy@0.001", "-o", dir / "a.fap"});
  EXPECT_EQ(same.status, 2) << same.err;
  EXPECT_TRUE(Contains(same.err, "fall on the same frame")) << same.err;
  EXPECT_EQ(RunCli({"animate", "neutral@0", "joy@1", "--fps", "0.5", "-o", dir / "a.fap"}).status, 2);
  EXPECT_EQ(RunCli({"animate", "neutral@0", "joy@1", "--fps", "12.5", "-o", dir / "a.fap"}).status, 2);
  EXPECT_FALSE(fs::exists(dir / "a.fap"));
  // 0.04 s apart at 25 fps: two frames, and the count said in the singular where it is one.
  const auto two = RunCli({"animate", "neutral@0", "joy@0.04", "-o", dir / "a.fap"});
  EXPECT_EQ(two.status, 0) << two.err;
  EXPECT_TRUE(Contains(two.err, "wrote 2 frames at 25 fps")) << two.err;
}

TEST(NewUserRound3, ModelMergeKnowsAModelHoweverStoredAndSaysWhatItDrops) {
  TempDir dir;
  // The same model re-indented: the same statistics, refused as the same path would be.
  WriteText(dir / "copy.json", nlohmann::json::parse(ReadAll(kModel)).dump(1));
  ASSERT_EQ(RunCli({"model", "show", dir / "copy.json"}).status, 0) << "the re-spaced copy is a model";
  const auto twice = RunCli({"model", "merge", dir / "copy.json", kModel, "-o", dir / "m.json"});
  EXPECT_EQ(twice.status, 2) << twice.err;
  EXPECT_TRUE(Contains(twice.err, "same model")) << twice.err;
  EXPECT_FALSE(fs::exists(dir / "m.json"));
  // A model with scatter matrices merged with one without: said.
  ASSERT_EQ(RunCli({"train", kManifest, "-o", dir / "t.json"}).status, 0);
  const auto diagonal = RunCli({"model", "merge", dir / "t.json", kRepo + "/models/ckplus-strong.json", "-o", dir / "d.json"});
  EXPECT_EQ(diagonal.status, 0) << diagonal.err;
  EXPECT_TRUE(Contains(diagonal.err, "ckplus-strong.json has no scatter matrices")) << diagonal.err;
}

TEST(NewUserRound3, IntensityNoneNeedsOnlyTheModelThatIsUsed) {
  TempDir dir;
  ASSERT_EQ(RunCli({"synth", "--out", dir / "mn", "--reference", "mean-neutral", "--per-class", "2", "--subjects", "2"}).status, 0);
  const auto r = RunCli({"classify", dir / "mn/synthetic-manifest.csv", "--intensity", "none"});
  EXPECT_NE(r.status, 2) << r.err;
  EXPECT_FALSE(Contains(r.err, "cannot classify --intensity none")) << r.err;
  // --classes six: the samples labelled neutral are not counted in the accuracy.
  const auto six = RunCli({"classify", dir / "mn/synthetic-manifest.csv", "--classes", "six"});
  EXPECT_TRUE(Contains(six.err, "labelled neutral left out of the accuracy")) << six.err;
  EXPECT_FALSE(Contains(six.err, "neutral 0/")) << six.err;
}

TEST(NewUserRound3, AByteOrderMarkIsNoContent) {
  TempDir dir;
  const std::string bom = "\xEF\xBB\xBF";
  // A manifest (paths made absolute), a FAP table and a CK+ text file, each as Excel's "CSV UTF-8" saves them.
  std::string manifest;
  for (const auto& l : Lines(ReadAll(kManifest))) {
    if (manifest.empty()) {
      manifest = l + "\n";
      continue;
    }
    std::vector<std::string> f;
    std::stringstream ss(l);
    for (std::string t; std::getline(ss, t, ',');) f.push_back(t);
    const std::string base = kRepo + "/data/synthetic-ckplus/";
    manifest += f[0] + "," + f[1] + "," + f[2] + "," + f[3] + "," + base + f[4] + "," + base + f[5] + "," + f[6] + "\n";
  }
  WriteText(dir / "bom-manifest.csv", bom + manifest);
  const auto m = RunCli({"classify", dir / "bom-manifest.csv"});
  EXPECT_EQ(m.status, 0) << m.err;
  WriteText(dir / "bom-table.csv", bom + FapTable(dir));
  const auto t = RunCli({"classify", dir / "bom-table.csv"});
  EXPECT_EQ(t.status, 0) << t.err;
  EXPECT_EQ(m.out, t.out);
  const std::vector<std::string> rows = Lines(manifest);
  std::vector<std::string> f;
  std::stringstream ss(rows[1]);
  for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
  WriteText(dir / "n.txt", bom + ReadAll(f[4]));
  const auto pair = RunCli({"classify", "--neutral", dir / "n.txt", "--expressive", f[5]});
  EXPECT_EQ(pair.status, 0) << pair.err;
}

TEST(NewUserRound3, InputsThatCannotBeReadAsTablesSaySoBeforeReading) {
  TempDir dir;
  ASSERT_EQ(RunCli({"extract", kManifest, "--format", "jsonl", "-o", dir / "e.jsonl"}).status, 0);
  // A FAP table with its columns in another order, or without id: told so, not "missing: neutral, expressive".
  const std::string table = FapTable(dir);
  WriteText(dir / "shuffled.csv", "subject,id" + table.substr(std::string("id,subject").size()));
  const auto shuffled = RunCli({"classify", dir / "shuffled.csv"});
  EXPECT_EQ(shuffled.status, 1) << shuffled.err;
  EXPECT_TRUE(Contains(shuffled.err, "expected FAP table columns")) << shuffled.err;
  EXPECT_FALSE(Contains(shuffled.err, "missing: neutral")) << shuffled.err;
  const auto jsonl = RunCli({"classify", dir / "e.jsonl"});
  EXPECT_EQ(jsonl.status, 1) << jsonl.err;
  EXPECT_TRUE(Contains(jsonl.err, "JSON lines")) << jsonl.err;
  const auto dash = RunCli({"classify", "-"});
  EXPECT_EQ(dash.status, 1) << dash.err;
  EXPECT_TRUE(Contains(dash.err, "standard input")) << dash.err;
  FapTable(dir);
  const auto pipe = RunShell("cat '" + (dir / "x.csv") + "' | " + FAPBAYES_BINARY + " classify /dev/stdin");
  EXPECT_EQ(pipe.status, 1) << pipe.err;
  EXPECT_TRUE(Contains(pipe.err, "is a pipe or a device")) << pipe.err;
  // A manifest naming a named pipe that nobody writes: an error, not a wait for ever.
  ASSERT_EQ(::mkfifo((dir / "fifo.pts").c_str(), 0600), 0);
  WriteText(dir / "fifo.csv", "subject,emotion,intensity,gender,neutral,expressive\ns1,joy,mild,,fifo.pts,fifo.pts\n");
  const auto fifo = RunShell("timeout 60 " + std::string(FAPBAYES_BINARY) + " classify '" + (dir / "fifo.csv") + "'");
  EXPECT_EQ(fifo.status, 1) << fifo.err;  // 124: timed out
  EXPECT_TRUE(Contains(fifo.err, "fifo.pts")) << fifo.err;
}

TEST(NewUserRound3, RowsWithNothingOrAbsurdValuesFailAloneAndNamedly) {
  TempDir dir;
  const std::string table = FapTable(dir);
  const std::size_t faps = 33, first = 6;  // id,subject,emotion,intensity,gender,reference, then the FAPs
  std::string empty = table;
  for (std::size_t k = 0; k < faps; ++k) empty = WithField(empty, 1, first + k, "");
  WriteText(dir / "empty.csv", empty);
  const auto e = RunCli({"classify", dir / "empty.csv"});
  EXPECT_EQ(e.status, 1) << e.err;
  EXPECT_TRUE(Contains(e.err, ":2: expected at least one FAP value")) << e.err;
  EXPECT_TRUE(Contains(e.err, " of 47 ")) << e.err;  // the row is not counted (it was "anger", counted right)
  WriteText(dir / "huge.csv", WithField(table, 5, first, "1e300"));
  const auto h = RunCli({"classify", dir / "huge.csv", "--covariance", "diagonal"});
  EXPECT_EQ(h.status, 1) << h.err;
  EXPECT_TRUE(Contains(h.err, ":6: expected a value of f3_open_jaw within")) << h.err;
  EXPECT_TRUE(Contains(h.err, "1 of 48 samples failed")) << h.err;  // the other rows of its block are scored
  const auto train = RunCli({"train", dir / "huge.csv", "-o", dir / "m.json"});
  EXPECT_EQ(train.status, 1) << train.err;
  // nan is unavailable, as an empty field.
  WriteText(dir / "nan.csv", WithField(table, 3, first + 2, "nan"));
  WriteText(dir / "blank.csv", WithField(table, 3, first + 2, ""));
  const auto n = RunCli({"classify", dir / "nan.csv"}), b = RunCli({"classify", dir / "blank.csv"});
  EXPECT_EQ(n.status, 0) << n.err;
  EXPECT_EQ(n.out, b.out);
  // A landmark far outside any image: named.
  const std::vector<std::string> rows = Lines(ReadAll(kManifest));
  std::vector<std::string> f;
  std::stringstream ss(rows[1]);
  for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
  std::string expressive = ReadAll(kRepo + "/data/synthetic-ckplus/" + f[5]);
  std::vector<std::string> lines = Lines(expressive);
  // CK+ text: one point a line; point 49 is line 49.
  ASSERT_EQ(lines.size(), 68u);
  lines.at(48) = "1e300 1e300";
  std::string bad;
  for (const auto& l : lines) bad += l + "\n";
  WriteText(dir / "huge49.txt", bad);
  const auto lm = RunCli({"extract", "--neutral", kRepo + "/data/synthetic-ckplus/" + f[4], "--expressive", dir / "huge49.txt"});
  EXPECT_EQ(lm.status, 1) << lm.err;
  EXPECT_TRUE(Contains(lm.err, "point 49: expected coordinates within")) << lm.err;
}

TEST(NewUserRound3, DisplayWidthCountsColumnsNotBytes) {
  // Typed by hand: 11 letters (accented ones one column each) and 3 CJK characters of 2 columns.
  EXPECT_EQ(DisplayWidth("\xC3\xBC" "n" "\xC3\xAF" "c" "\xC3\xB8" "d" "\xC3\xA9" "_id_" "\xE6\x97\xA5\xE6\x9C\xAC\xE8\xAA\x9E"), 17u);
  EXPECT_EQ(DisplayWidth("plain"), 5u);
  EXPECT_EQ(DisplayWidth("e\xCC\x81"), 1u);  // e and a combining acute
  EXPECT_EQ(DisplayWidth("\xFF"), 1u);       // not UTF-8: a byte, a column
}

TEST(NewUserRound3, WordingSaysWhatHappened) {
  TempDir dir;
  // One field on a CK+ line: "1 field".
  std::string one;
  for (int k = 0; k < 68; ++k) one += k == 4 ? "1.0\n" : "1.0 2.0\n";
  WriteText(dir / "one.txt", one);
  const auto f = RunCli({"extract", "--neutral", dir / "one.txt", "--expressive", dir / "one.txt"});
  EXPECT_TRUE(Contains(f.err, "found 1 field")) << f.err;
  EXPECT_FALSE(Contains(f.err, "1 fields")) << f.err;
  // boost's wording for an extra argument is replaced.
  const auto extra = RunCli({"classify", kManifest, kManifest});
  EXPECT_EQ(extra.status, 2);
  EXPECT_TRUE(Contains(extra.err, "too many arguments")) << extra.err;
  // Defaults without float noise; help that fits the command.
  const auto help = RunCli({"train", "--help"});
  EXPECT_FALSE(Contains(help.out, "of the pair")) << help.out;
  EXPECT_TRUE(Contains(RunCli({"classify", "--help"}).out, "(=1e-9)"));
  EXPECT_FALSE(Contains(RunCli({"model", "--help"}).out, "0.8000000")) << RunCli({"model", "--help"}).out;
  // McNemar's p to 4 significant digits.
  const auto cmp = RunCli({"evaluate", kManifest, "--covariance", "diagonal,shared"});
  const std::size_t at = cmp.out.find("McNemar's exact test p = ");
  ASSERT_NE(at, std::string::npos) << cmp.out;
  const std::string p = cmp.out.substr(at + 25, cmp.out.find('\n', at) - at - 25);
  EXPECT_LE(p.size(), 10u) << p;
  // A bad --neutral file is its own error, not "no input could be read".
  ASSERT_EQ(RunCli({"animate", "neutral@0", "joy:strong@1", "-o", dir / "a.fap", "--landmarks", dir / "s.csv"}).status, 0);
  WriteText(dir / "bad.pts", "nothing\n");
  const auto neutral = RunCli({"timeline", dir / "s.csv", "--neutral", dir / "bad.pts"});
  EXPECT_EQ(neutral.status, 1) << neutral.err;
  EXPECT_TRUE(Contains(neutral.err, "bad.pts")) << neutral.err;
  EXPECT_FALSE(Contains(neutral.err, "no input could be read")) << neutral.err;
  // Events as JSON lines with --format jsonl.
  ASSERT_EQ(RunCli({"timeline", dir / "s.csv", "--format", "jsonl", "-o", dir / "t.jsonl", "--events", dir / "e.jsonl"}).status, 0);
  const std::vector<std::string> events = Lines(ReadAll(dir / "e.jsonl"));
  ASSERT_FALSE(events.empty());
  for (const auto& l : events) EXPECT_EQ(l.substr(0, 11), "{\"source\":\"") << l;
}

TEST(NewUserRound3, AFapTableSaysItsMeasurementAndAModelOfAnotherIsRefused) {
  TempDir dir;
  ASSERT_EQ(RunCli({"extract", kManifest, "--measurement", "no-rigid", "-o", dir / "nr.csv"}).status, 0);
  EXPECT_EQ(Lines(ReadAll(dir / "nr.csv")).front().substr(0, 52), "id,subject,emotion,intensity,gender,reference,measur");
  // Classified with the default (ckplus-reference) model: refused, not silently wrong.
  const auto wrong = RunCli({"classify", dir / "nr.csv"});
  EXPECT_EQ(wrong.status, 1) << wrong.err;
  EXPECT_TRUE(Contains(wrong.err, "measured with no-rigid, the model with ckplus-reference")) << wrong.err;
  EXPECT_TRUE(wrong.out.empty()) << wrong.out.substr(0, 100);
  // A model trained on it is of its measurement, and classifies it.
  ASSERT_EQ(RunCli({"train", dir / "nr.csv", "-o", dir / "nr.json"}).status, 0);
  EXPECT_TRUE(Contains(ReadAll(dir / "nr.json"), "\"measurement\":\"no-rigid\""));
  EXPECT_EQ(RunCli({"classify", dir / "nr.csv", "--model", dir / "nr.json"}).status, 0);
  EXPECT_EQ(RunCli({"evaluate", dir / "nr.csv", "--no-train", "--model", kModel}).status, 1);
  // A table of the default measurement has no such column (as before), and a no-rigid model refuses it.
  const std::string table = FapTable(dir);
  EXPECT_FALSE(Contains(Lines(table).front(), "measurement"));
  EXPECT_EQ(RunCli({"classify", dir / "x.csv", "--model", dir / "nr.json"}).status, 1);
  // One table, one measurement: a row of another is an error of that row.
  const std::string nr = ReadAll(dir / "nr.csv");
  WriteText(dir / "mixed.csv", WithField(nr, 4, 6, "raw"));
  const auto mixed = RunCli({"classify", dir / "mixed.csv", "--model", dir / "nr.json"});
  EXPECT_EQ(mixed.status, 1) << mixed.err;
  EXPECT_TRUE(Contains(mixed.err, ":5: expected the measurement no-rigid")) << mixed.err;
  EXPECT_TRUE(Contains(mixed.err, "1 of 48 samples failed")) << mixed.err;
}

TEST(NewUserRound3, DamagedFieldsAreBlamedWhereTheyAre) {
  TempDir dir;
  // A model's unknown measurement is the model file's fault, not an option's.
  std::string model = ReadAll(kModel);
  const std::string field = "\"measurement\":\"ckplus-reference\"";
  const std::size_t at = model.find(field);
  ASSERT_NE(at, std::string::npos);
  model.replace(at, field.size(), "\"measurement\":\"bogus\"");
  WriteText(dir / "bogus.json", model);
  const auto r = RunCli({"classify", kManifest, "--model", dir / "bogus.json"});
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_TRUE(Contains(r.err, "bogus.json: provenance.measurement")) << r.err;
  EXPECT_FALSE(Contains(r.err, "--measurement:")) << r.err;
  // OpenFace frame numbers and face ids that do not fit: errors naming them, not wrapped numbers.
  ASSERT_EQ(RunCli({"animate", "neutral@0", "joy:strong@1", "-o", dir / "a.fap", "--landmarks", dir / "s.csv"}).status, 0);
  std::vector<std::string> lines = Lines(ReadAll(dir / "s.csv"));
  ASSERT_EQ(lines[1].substr(0, 2), "1,") << lines[1].substr(0, 40);
  lines[1] = "1e30" + lines[1].substr(1);
  std::string text;
  for (const auto& l : lines) text += l + "\n";
  WriteText(dir / "big-frame.csv", text);
  const auto t = RunCli({"timeline", dir / "big-frame.csv"});
  EXPECT_EQ(t.status, 1) << t.err;
  EXPECT_TRUE(Contains(t.err, "expected a frame number")) << t.err;
  // Old Mac line endings: the same frames as with LF.
  std::string cr = ReadAll(dir / "s.csv");
  std::replace(cr.begin(), cr.end(), '\n', '\r');
  WriteText(dir / "cr.csv", cr);
  const auto lf_run = RunCli({"timeline", dir / "s.csv"}), cr_run = RunCli({"timeline", dir / "cr.csv"});
  EXPECT_EQ(cr_run.status, 0) << cr_run.err;
  EXPECT_EQ(Lines(cr_run.out).size(), Lines(lf_run.out).size());
  // Timestamps: one throughout is read as frame / fps (the joy event still found); a run that stands still is an error.
  const auto set_timestamps = [&](const std::function<std::string(std::size_t)>& value) {
    std::vector<std::string> rows = Lines(ReadAll(dir / "s.csv"));
    for (std::size_t k = 1; k < rows.size(); ++k) {
      std::vector<std::string> f;
      std::stringstream ss(rows[k]);
      for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
      f.at(2) = value(k);  // frame, face_id, timestamp, ...
      rows[k].clear();
      for (std::size_t c = 0; c < f.size(); ++c) rows[k] += (c ? "," : "") + f[c];
    }
    std::string out;
    for (const auto& r : rows) out += r + "\n";
    return out;
  };
  ASSERT_TRUE(Contains(Lines(ReadAll(dir / "s.csv")).front(), "timestamp"));
  WriteText(dir / "ts0.csv", set_timestamps([](std::size_t) { return std::string(" 0"); }));
  const auto ts0 = RunCli({"timeline", dir / "ts0.csv", "--events", dir / "ev0.csv", "-o", "/dev/null"});
  EXPECT_EQ(ts0.status, 0) << ts0.err;
  EXPECT_TRUE(Contains(ReadAll(dir / "ev0.csv"), ",joy,")) << ReadAll(dir / "ev0.csv");
  WriteText(dir / "still.csv", set_timestamps([](std::size_t k) { return k >= 10 && k < 20 ? std::string(" 0.36") : " " + FormatNumber((k - 1) * 0.04); }));
  const auto still = RunCli({"timeline", dir / "still.csv"});
  EXPECT_EQ(still.status, 1) << still.err;
  EXPECT_TRUE(Contains(still.err, "stand still")) << still.err;
  // file#0 is no set number.
  const auto zero = RunCli({"classify", "--expressive", kRepo + "/data/synthetic-ckplus/landmarks/synth001/synth001_anger_0001_expressive.txt#0"});
  EXPECT_EQ(zero.status, 1) << zero.err;
  EXPECT_TRUE(Contains(zero.err, "found #0")) << zero.err;
  // Key frames far beyond the frame limit: a usage error, not an allocator's message.
  const auto huge = RunCli({"animate", "neutral@0", "joy@1e308", "-o", dir / "h.fap"});
  EXPECT_EQ(huge.status, 2) << huge.err;
  EXPECT_TRUE(Contains(huge.err, "beyond 10000000 frames")) << huge.err;
}

TEST(NewUserRound3, ALargeImglabFileNamesTheLineOfItsError) {
  // 3,000 boxes of 68 parts, one element a line: box b starts at line 3 + 70 b, its part k at the line after + k.
  std::string xml = "<?xml version='1.0'?>\n<dataset><images><image file='a.jpg'>\n";
  for (int b = 0; b < 3000; ++b) {
    xml += "<box top='0' left='0' width='10' height='10'>\n";
    for (int k = 0; k < 68; ++k) {
      const bool bad = b == 2999 && k == 67;
      xml += "<part name='" + std::string(k < 10 ? "0" : "") + std::to_string(k) + "' x='" + (bad ? "oops" : "1") + "' y='2'/>\n";
    }
    xml += "</box>\n";
  }
  xml += "</image></images></dataset>\n";
  const std::size_t line = 3 + 70 * 2999 + 1 + 67;
  try {
    ParseLandmarks(xml, "big.xml");
    ADD_FAILURE() << "expected an error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), line) << e.what();
  }
}

TEST(NewUserRound3, MadeIdsAndGivenIdsNeverCollideSilently) {
  TempDir dir;
  const std::string base = kRepo + "/data/synthetic-ckplus/landmarks/synth001/";
  const std::string n = base + "synth001_anger_0001_neutral.txt", e = base + "synth001_anger_0001_expressive.txt";
  const std::string stem = "synth001_anger_0001_expressive";
  // (no id), (no id) -> stem_row3 made, then stem_row3 given: the error says line 3 made it, not gave it.
  WriteText(dir / "a.csv", "subject,emotion,intensity,gender,neutral,expressive,id\ns1,anger,mild,," + n + "," + e + ",\ns2,anger,mild,," + n + "," + e +
                               ",\ns3,anger,mild,," + n + "," + e + "," + stem + "_row3\n");
  const auto a = RunCli({"extract", dir / "a.csv"});
  EXPECT_EQ(a.status, 1) << a.err;
  EXPECT_TRUE(Contains(a.err, ":4: expected a unique id, found \"" + stem + "_row3\" again (line 3 has it as the id made from its file name)")) << a.err;
  // stem_row3 given first, then (no id), (no id): the made one that would repeat it takes a count.
  WriteText(dir / "b.csv", "subject,emotion,intensity,gender,neutral,expressive,id\ns1,anger,mild,," + n + "," + e + "," + stem + "_row4\ns2,anger,mild,," + n + "," + e +
                               ",\ns3,anger,mild,," + n + "," + e + ",\n");
  const auto b = RunCli({"extract", dir / "b.csv"});
  EXPECT_EQ(b.status, 0) << b.err;
  const std::vector<std::string> rows = Lines(b.out);
  ASSERT_EQ(rows.size(), 4u) << b.out;
  EXPECT_EQ(rows[1].substr(0, rows[1].find(',')), stem + "_row4");
  EXPECT_EQ(rows[2].substr(0, rows[2].find(',')), stem);
  EXPECT_EQ(rows[3].substr(0, rows[3].find(',')), stem + "_row4-2");
}

TEST(NewUserRound3, APositionalArgumentIsNoOption) {
  const auto r = RunCli({"classify", "--dataset", kManifest});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_TRUE(Contains(r.err, "without --dataset")) << r.err;
  EXPECT_EQ(RunCli({"timeline", "--inputs", kManifest}).status, 2);
  EXPECT_EQ(RunCli({"classify", kManifest, "-o", "/dev/null"}).status, 0);
}

TEST(NewUserRound3, EveryPanelOfATimelinePlotIsWhollyInTheImage) {
  for (std::size_t n : {1u, 2u, 3u, 5u}) {
    BandPlot plot;
    plot.title = "t";
    plot.x_label = "time (s)";
    plot.bands = {"a", "b"};
    for (std::size_t k = 0; k < n; ++k) {
      BandPanel p;
      p.title = "panel " + std::to_string(k);
      p.x = {0, 1, 2};
      p.values = Eigen::MatrixXd::Constant(3, 2, 0.5);
      plot.panels.push_back(p);
    }
    const std::string png = RenderBands(plot, "t.png");
    const cv::Mat img = cv::imdecode(std::vector<unsigned char>(png.begin(), png.end()), cv::IMREAD_COLOR);
    ASSERT_FALSE(img.empty());
    // Each panel is framed by a black rectangle: two rows of black across the plot's width, both in the image,
    // the last with room below it for its ticks and the axis title.
    std::vector<int> borders;
    for (int y = 0; y < img.rows; ++y) {
      int black = 0;
      for (int x = 100; x < img.cols - 50; ++x) black += img.at<cv::Vec3b>(y, x) == cv::Vec3b(0, 0, 0);
      if (black > (img.cols - 150) * 9 / 10) borders.push_back(y);
    }
    EXPECT_EQ(borders.size(), 2 * n) << n << " panels";
    if (!borders.empty()) {
      EXPECT_GE(img.rows - borders.back(), 45) << n << " panels: the last panel's ticks and the axis title are cut";
    }
  }
}

TEST(NewUserRound3, AnUnreadableImageFrameIsLostNotTheWholeSequence) {
  if (!fs::exists("/usr/share/dlib/shape_predictor_68_face_landmarks.dat")) GTEST_SKIP() << "no shape predictor (apt-get install libdlib-data)";
  TempDir dir;
  const std::string photo = kRepo + "/data/photos/Tom_Cruise_avp_2014_4.jpg";
  fs::create_directories(dir / "frames");
  for (int k = 1; k <= 4; ++k) fs::copy_file(photo, dir / ("frames/f0" + std::to_string(k) + ".jpg"));
  const std::string text = ReadAll(photo);
  WriteText(dir / "frames/f02.jpg", text.substr(0, 2000));  // truncated
  const auto r = RunCli({"timeline", dir / "frames", "-o", dir / "t.csv"});
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_TRUE(Contains(r.err, "f02.jpg")) << r.err;
  EXPECT_TRUE(Contains(r.err, "counted as lost")) << r.err;
  const std::vector<std::string> rows = Lines(ReadAll(dir / "t.csv"));
  ASSERT_EQ(rows.size(), 5u) << ReadAll(dir / "t.csv");  // a header and the 4 frames
  EXPECT_TRUE(Contains(rows[2], ",2,")) << rows[2];
  EXPECT_TRUE(Contains(rows[2], ",lost,")) << rows[2];
  EXPECT_FALSE(Contains(rows[3], ",lost,")) << rows[3];
}

TEST(NewUserRound3, InternalMessagesDoNotReachTheUser) {
  TempDir dir;
  WriteText(dir / "bad.dat", "not a predictor\n");
  const auto r = RunCli({"detect", kRepo + "/data/photos/Tom_Cruise_avp_2014_4.jpg", "-o", dir / "d", "--predictor", dir / "bad.dat"});
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_TRUE(Contains(r.err, "cannot read the shape predictor model")) << r.err;
  EXPECT_FALSE(Contains(r.err, "ERROR:")) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  // A count that could only exhaust memory is refused up front.
  EXPECT_EQ(RunCli({"evaluate", kManifest, "--repeats", "100000000"}).status, 2);
}

}  // namespace
}  // namespace fapbayes

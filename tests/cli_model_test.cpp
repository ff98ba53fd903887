#include <gtest/gtest.h>

#include <random>

#include "landmarks/landmark_io.hpp"
#include "measure/fap_table.hpp"
#include "model/model_io.hpp"
#include "synth/face_synth.hpp"
#include "test_util.hpp"

namespace fapbayes {
namespace {

using test::RunCli;
using test::TempDir;
using test::WriteText;
using test::Contains;

const std::string kRepo = FAPBAYES_SOURCE_DIR;

// A FAP table of n labelled rows drawn around the CK+ model's means.
void WriteFapTable(const std::string& path, int n, unsigned seed, int first_id = 0) {
  const Model m = ReadModel(kRepo + "/models/ckplus-strong.json");
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> d(0, 1);
  std::ofstream out(path);
  FapTableWriter w(out, m.faps(), TableFormat::kCsv);
  for (int s = 0; s < n; ++s) {
    const auto e = static_cast<Emotion>(s % 6);
    const auto& cell = *m.FindCell({e, CellGender::kMixt, Intensity::kStrong});
    FapRow row{"id" + std::to_string(first_id + s), "subj" + std::to_string(s % 7), e, Intensity::kStrong,
               (s / 6) % 2 ? Gender::kFemale : Gender::kMale, Reference::kOwnNeutral, Eigen::VectorXd(m.num_faps())};
    for (int f = 0; f < m.num_faps(); ++f) row.values[f] = cell[static_cast<std::size_t>(f)]->mean + 0.5 * cell[static_cast<std::size_t>(f)]->sd * d(rng);
    w.Write(row);
  }
}

TEST(CliModel, ShowPrintsCellsWithVariationRanges) {
  const auto r = RunCli({"model", "show", kRepo + "/models/paper-table2.json"});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("joy/female/mild"), std::string::npos);
  EXPECT_NE(r.out.find("f12_raise_l_cornerlip"), std::string::npos);
  EXPECT_NE(r.out.find("[96.0, 262.0]"), std::string::npos) << r.out.substr(0, 1500);  // 179 +- 83
}

TEST(CliModel, ImportWritesTheShippedModel) {
  FAPBAYES_REQUIRE_SHARED(shared);
  TempDir dir;
  const auto r = RunCli({"model", "import", shared + "/reference/ckplus-fap-statistics.csv", "-o", dir / "m.json", "--source", "CK+"});
  ASSERT_EQ(r.status, 0) << r.err;
  const Model fresh = ReadModel(dir / "m.json"), shipped = ReadModel(kRepo + "/models/ckplus-strong.json");
  EXPECT_EQ(FormatModel(fresh).substr(FormatModel(fresh).find("\"faps\"")), FormatModel(shipped).substr(FormatModel(shipped).find("\"faps\"")));
  EXPECT_EQ(fresh.provenance.source, "CK+");
}

TEST(CliModel, TrainThenMergeEqualsTrainingOnTheUnion) {
  TempDir dir;
  WriteFapTable(dir / "a.csv", 60, 1, 0);
  WriteFapTable(dir / "b.csv", 90, 2, 100);
  std::string all = test::ReadAll(dir / "a.csv");
  const std::string b = test::ReadAll(dir / "b.csv");
  all += b.substr(b.find('\n') + 1);
  WriteText(dir / "all.csv", all);
  for (const char* name : {"a", "b", "all"}) {
    const auto r = RunCli({"train", dir / (std::string(name) + ".csv"), "-o", dir / (std::string(name) + ".json")});
    ASSERT_EQ(r.status, 0) << r.err;
  }
  ASSERT_EQ(RunCli({"model", "merge", dir / "a.json", dir / "b.json", "-o", dir / "ab.json"}).status, 0);
  const Model merged = ReadModel(dir / "ab.json"), union_model = ReadModel(dir / "all.json");
  ASSERT_EQ(merged.cells().size(), union_model.cells().size());
  EXPECT_EQ(union_model.cells().size(), 6u * 3u);  // female, male and mixt per emotion
  for (const auto& [key, cell] : union_model.cells()) {
    for (std::size_t c = 0; c < cell.size(); ++c) {
      EXPECT_NEAR((*merged.FindCell(key))[c]->mean, cell[c]->mean, 1e-9);
      EXPECT_NEAR((*merged.FindCell(key))[c]->sd, cell[c]->sd, 1e-9);
    }
  }
}

// The one policy for unavailable values (model/train.hpp): the default
// (shared) leaves a sample with an empty FAP out, says so and keeps the
// scatter matrices; --covariance diagonal uses every available value.
TEST(CliModel, TrainLeavesOutSamplesLackingAFapAndSaysHowMany) {
  TempDir dir;
  WriteFapTable(dir / "t.csv", 60, 5);
  std::string table = test::ReadAll(dir / "t.csv");
  // Empty the second field after the labels of the 3rd data row: cut one FAP value out of it.
  std::size_t at = 0;
  for (int line = 0; line < 3; ++line) at = table.find('\n', at) + 1;
  const std::size_t row_end = table.find('\n', at);
  const std::size_t last_comma = table.rfind(',', row_end);
  table.erase(last_comma + 1, row_end - last_comma - 1);
  WriteText(dir / "t.csv", table);
  const auto shared = RunCli({"train", dir / "t.csv", "-o", dir / "s.json"});
  ASSERT_EQ(shared.status, 0) << shared.err;
  EXPECT_TRUE(Contains(shared.err, "1 sample of 60 lacks some FAPs and was left out")) << shared.err;
  const Model s = ReadModel(dir / "s.json");
  EXPECT_TRUE(s.has_scatter());
  double n = 0;
  for (const auto& [key, count] : s.counts()) n += count;
  EXPECT_EQ(n, 59);
  const auto diagonal = RunCli({"train", dir / "t.csv", "--covariance", "diagonal", "-o", dir / "d.json"});
  ASSERT_EQ(diagonal.status, 0) << diagonal.err;
  EXPECT_FALSE(Contains(diagonal.err, "left out")) << diagonal.err;
  const Model d = ReadModel(dir / "d.json");
  EXPECT_FALSE(d.has_scatter());
  n = 0;
  for (const auto& [key, count] : d.counts()) n += count;
  EXPECT_EQ(n, 60);
  const auto bad = RunCli({"train", dir / "t.csv", "--covariance", "full", "-o", dir / "x.json"});
  EXPECT_EQ(bad.status, 2);
  EXPECT_TRUE(Contains(bad.err, "expected shared or diagonal, found 'full'")) << bad.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "x.json"));
}

TEST(CliClassify, ClassifiesAFapTableAndReportsAccuracy) {
  TempDir dir;
  WriteFapTable(dir / "t.csv", 120, 3);
  const auto r = RunCli({"classify", dir / "t.csv", "-o", dir / "p.csv"});
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string p = test::ReadAll(dir / "p.csv");
  // Both shipped models by default (a table may hold rows without a neutral frame): a p_neutral column, 0 for own-neutral rows.
  EXPECT_EQ(p.rfind("id,true,predicted,intensity,reference,p_anger,p_disgust,p_fear,p_joy,p_sadness,p_surprise,p_neutral\n", 0), 0u);
  EXPECT_NE(p.find(",own-neutral,"), std::string::npos);
  EXPECT_EQ(p.find(",mean-neutral,"), std::string::npos);
  EXPECT_EQ(std::count(p.begin(), p.end(), '\n'), 121);
  EXPECT_NE(r.err.find("accuracy: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("of 120 labelled samples correct"), std::string::npos) << r.err;
  // Rows drawn at half an sd around the class means are mostly recognised.
  const double accuracy = std::stod(r.err.substr(r.err.find("accuracy: ") + 10));
  EXPECT_GT(accuracy, 0.7);
  const auto table = RunCli({"classify", dir / "t.csv", "--format", "table"});
  EXPECT_EQ(table.status, 0);
  const std::string last = table.out.substr(table.out.rfind('\n', table.out.size() - 2) + 1);
  EXPECT_EQ(last.rfind("accuracy: ", 0), 0u) << last;
  const auto jsonl = RunCli({"classify", dir / "t.csv", "--format", "jsonl", "--priors", "trained"});
  EXPECT_EQ(jsonl.status, 0);
  EXPECT_EQ(jsonl.out.rfind("{\"id\":\"id0\",\"true\":\"anger\",\"predicted\":", 0), 0u) << jsonl.out.substr(0, 200);
}

TEST(CliClassify, ClassifiesALandmarkPair) {
  TempDir dir;
  // The CK+ mean surprise, put on the mean face.
  const LandmarkSet n = test::MeanNeutralFace(2.0, 300, 260);
  const Model m = ReadModel(kRepo + "/models/ckplus-strong.json");
  const auto& cell = *m.FindCell({Emotion::kSurprise, CellGender::kMixt, Intensity::kStrong});
  Eigen::VectorXd means(m.num_faps());
  for (int f = 0; f < m.num_faps(); ++f) means[f] = cell[static_cast<std::size_t>(f)]->mean;
  const LandmarkSet e = ApplyFaps(n, m.faps(), means);
  WriteText(dir / "n.pts", FormatPts(n));
  WriteText(dir / "e.pts", FormatPts(e));
  const auto r = RunCli({"classify", "--neutral", dir / "n.pts", "--expressive", dir / "e.pts", "--emotion", "surprise"});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out.substr(r.out.find('\n') + 1).rfind("pair,surprise,surprise,strong,", 0), 0u) << r.out;
}

TEST(CliClassify, ModelMismatchesAreClearErrors) {
  TempDir dir;
  WriteFapTable(dir / "t.csv", 12, 4);
  const auto mild = RunCli({"classify", dir / "t.csv", "--intensity", "mild", "--model", kRepo + "/models/ckplus-strong.json"});
  EXPECT_EQ(mild.status, 1);
  EXPECT_NE(mild.err.find("ckplus-strong.json: the model has no mild cells"), std::string::npos) << mild.err;
  // The one gender rule: the mixt cells where the model has no female ones, said in a note (classify, synth and animate alike).
  const auto female = RunCli({"classify", dir / "t.csv", "--gender", "female", "--model", kRepo + "/models/ckplus.json"});
  EXPECT_EQ(female.status, 0) << female.err;
  EXPECT_NE(female.err.find("note: " + kRepo + "/models/ckplus.json has no female cells: its mixt cells are used"), std::string::npos) << female.err;
  const auto same = RunCli({"classify", dir / "t.csv", "--model", kRepo + "/models/ckplus.json"});
  EXPECT_EQ(female.out, same.out);  // mixt cells: the same posteriors as without a gender
  for (const std::vector<std::string>& command : std::vector<std::vector<std::string>>{
           {"synth", "--gender", "female", "--out", dir / "s", "--per-class", "1"}, {"animate", "neutral@0", "joy@1", "--gender", "female", "-o", dir / "a.fap"}}) {
    const auto r = RunCli(command);
    EXPECT_EQ(r.status, 0) << command[0] << ": " << r.err;
    EXPECT_NE(r.err.find("has no female cells: its mixt cells are used"), std::string::npos) << command[0] << ": " << r.err;
  }
  WriteText(dir / "few.csv", "id,subject,emotion,intensity,gender,f3_open_jaw,f31_raise_l_i_eyebrow\nx,s,joy,strong,male,1,2\n");
  const auto few = RunCli({"classify", dir / "few.csv"});
  EXPECT_EQ(few.status, 1);
  EXPECT_NE(few.err.find(dir / "few.csv: expected the model's FAP columns, missing: f4_lower_t_midlip"), std::string::npos) << few.err;
  WriteText(dir / "bad.json", "{\"format\": \"fapbayes-model\", \"version\": 3}");
  const auto bad = RunCli({"classify", dir / "t.csv", "--model", dir / "bad.json"});
  EXPECT_EQ(bad.status, 1);
  EXPECT_NE(bad.err.find(dir / "bad.json: version:"), std::string::npos) << bad.err;
  EXPECT_EQ(RunCli({"classify", dir / "t.csv", "--priors", "fancy"}).status, 2);
  // The one reading of the settings (ParseClassifierOptions), with the CLI's flag names; an infinite smoothing is refused as in Python.
  const auto inf = RunCli({"classify", dir / "t.csv", "--var-smoothing", "inf"});
  EXPECT_EQ(inf.status, 2);
  EXPECT_TRUE(Contains(inf.err, "--var-smoothing: expected a finite number >= 0, found inf")) << inf.err;
  EXPECT_TRUE(Contains(RunCli({"classify", dir / "t.csv", "--variance", "mle"}).err, "--variance: expected sample or ml, found 'mle'"));
  const auto trained = RunCli({"classify", dir / "t.csv", "--model", kRepo + "/models/paper-table2.json", "--priors", "trained"});
  EXPECT_EQ(trained.status, 1);
  EXPECT_NE(trained.err.find("no training counts"), std::string::npos) << trained.err;
}

TEST(CliClassify, BadRowsAreReportedAndTheOthersClassified) {
  TempDir dir;
  WriteFapTable(dir / "t.csv", 6, 5);
  std::string text = test::ReadAll(dir / "t.csv");
  const auto third = text.find('\n', text.find('\n', text.find('\n') + 1) + 1) + 1;  // start of line 4
  text.insert(third, "bad,s,joy,strong,male,1,2\n");
  WriteText(dir / "t.csv", text);
  const auto r = RunCli({"classify", dir / "t.csv", "--format", "csv"});
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find(dir / "t.csv:4: expected 39 fields"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 7);  // header + 6 good rows
}

}  // namespace
}  // namespace fapbayes

#include <gtest/gtest.h>

#include <random>

#include "model/import.hpp"
#include "model/model_io.hpp"
#include "model/train.hpp"
#include "mpeg4/faps.hpp"
#include "test_util.hpp"

namespace fapbayes {
namespace {

using test::ExpectInputError;
using test::TempDir;
using test::WriteText;

const std::string kRepo = FAPBAYES_SOURCE_DIR;

Model TrainRandom(unsigned seed, int samples) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, 40.0);
  std::uniform_int_distribution<int> pick(0, 5);
  Trainer t(Table1Faps());
  for (int s = 0; s < samples; ++s) {
    const auto e = static_cast<Emotion>(pick(rng));
    const Gender g = s % 3 == 0 ? Gender::kFemale : s % 3 == 1 ? Gender::kMale : Gender::kUnknown;
    Eigen::VectorXd x(33);
    for (int f = 0; f < 33; ++f) x[f] = 10.0 * static_cast<int>(e) * (f % 5) + noise(rng);
    if (s % 7 == 0) x[4] = NAN;
    t.Add(e, g, s % 2 ? Intensity::kMild : Intensity::kStrong, x);
  }
  return t.Finish({"random", "2026-01-01", "ckplus-reference", ""});
}

TEST(Model, TrainingPoolsGendersIntoMixtCells) {
  // Per-FAP statistics only (the diagonal covariance's training), where an unavailable value leaves only its FAP.
  Trainer t({3, 31}, /*with_scatter=*/false);
  t.Add(Emotion::kJoy, Gender::kFemale, Intensity::kStrong, Eigen::Vector2d(1, 10));
  t.Add(Emotion::kJoy, Gender::kFemale, Intensity::kStrong, Eigen::Vector2d(3, 14));
  t.Add(Emotion::kJoy, Gender::kUnknown, Intensity::kStrong, Eigen::Vector2d(5, NAN));
  EXPECT_FALSE(t.Add(std::nullopt, Gender::kMale, Intensity::kStrong, Eigen::Vector2d(0, 0)));
  EXPECT_FALSE(t.Add(Emotion::kJoy, Gender::kMale, Intensity::kUnknown, Eigen::Vector2d(0, 0)));
  const Model m = t.Finish({});
  const auto& female = *m.FindCell({Emotion::kJoy, CellGender::kFemale, Intensity::kStrong});
  const auto& mixt = *m.FindCell({Emotion::kJoy, CellGender::kMixt, Intensity::kStrong});
  EXPECT_EQ(female[0]->n, 2);
  EXPECT_DOUBLE_EQ(female[0]->mean, 2.0);
  EXPECT_DOUBLE_EQ(female[0]->sd, std::sqrt(2.0));
  EXPECT_EQ(mixt[0]->n, 3);
  EXPECT_DOUBLE_EQ(mixt[0]->mean, 3.0);
  EXPECT_DOUBLE_EQ(mixt[0]->sd, 2.0);
  EXPECT_EQ(mixt[1]->n, 2);  // the NaN is left out
  EXPECT_DOUBLE_EQ(mixt[1]->mean, 12.0);
  EXPECT_EQ(m.FindCell({Emotion::kJoy, CellGender::kMale, Intensity::kStrong}), nullptr);
  EXPECT_EQ(m.counts().at({Emotion::kJoy, Intensity::kStrong}), 3.0);
}

TEST(Model, MergeOfModelsTrainedOnDisjointDataEqualsTrainingOnTheUnion) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> d(50.0, 30.0);
  Trainer a(Table1Faps()), b(Table1Faps()), both(Table1Faps());
  for (int s = 0; s < 300; ++s) {
    Eigen::VectorXd x(33);
    for (int f = 0; f < 33; ++f) x[f] = d(rng) * (1 + f % 3);
    const auto e = static_cast<Emotion>(s % 6);
    const Gender g = s % 4 == 0 ? Gender::kMale : Gender::kFemale;
    (s < 120 ? a : b).Add(e, g, Intensity::kStrong, x);
    both.Add(e, g, Intensity::kStrong, x);
  }
  const Model merged = MergeModels(a.Finish({}), b.Finish({}), "a", "b");
  const Model reference = both.Finish({});
  ASSERT_EQ(merged.cells().size(), reference.cells().size());
  for (const auto& [key, cell] : reference.cells()) {
    const auto* m = merged.FindCell(key);
    ASSERT_NE(m, nullptr) << ToString(key);
    for (std::size_t c = 0; c < cell.size(); ++c) {
      EXPECT_EQ((*m)[c]->n, cell[c]->n);
      EXPECT_NEAR((*m)[c]->mean, cell[c]->mean, 1e-9);
      EXPECT_NEAR((*m)[c]->sd, cell[c]->sd, 1e-9);
      EXPECT_NEAR((*m)[c]->m2, cell[c]->m2, 1e-9 * cell[c]->m2);
    }
  }
  EXPECT_EQ(merged.counts(), reference.counts());
}

TEST(Model, MergeRefusesStatisticsWithoutCounts) {
  const Model paper = ReadModel(kRepo + "/models/paper-table2.json");
  ExpectInputError([&] { MergeModels(paper, paper, "p1.json", "p2.json"); }, {"p1.json", "no sample counts"});
  Model other(std::vector<int>{3, 4});
  ExpectInputError([&] { MergeModels(paper, other, "p1.json", "o.json"); }, {"o.json", "FAP columns differ"});
}

TEST(Model, SaveAndLoadRoundTripsEveryNumber) {
  TempDir dir;
  const Model m = TrainRandom(3, 400);
  WriteModel(m, dir / "m.json");
  const Model back = ReadModel(dir / "m.json");
  EXPECT_EQ(back.faps(), m.faps());
  EXPECT_EQ(back.counts(), m.counts());
  EXPECT_EQ(back.provenance.source, "random");
  ASSERT_EQ(back.cells().size(), m.cells().size());
  for (const auto& [key, cell] : m.cells()) {
    const auto& other = *back.FindCell(key);
    for (std::size_t c = 0; c < cell.size(); ++c) {
      ASSERT_EQ(other[c].has_value(), cell[c].has_value());
      if (!cell[c]) continue;
      EXPECT_EQ(other[c]->mean, cell[c]->mean);
      EXPECT_EQ(other[c]->sd, cell[c]->sd);
      EXPECT_EQ(other[c]->m2, cell[c]->m2);
      EXPECT_EQ(other[c]->n, cell[c]->n);
    }
  }
}

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return s.replace(at, from.size(), to);
}

TEST(Model, MalformedModelFilesNameTheFileAndTheField) {
  const std::string good = test::ReadAll(kRepo + "/models/ckplus-strong.json");
  ASSERT_NO_THROW(ParseModel(good, "m.json"));
  ExpectInputError([&] { ParseModel(good.substr(0, good.size() / 2), "m.json"); }, {"m.json:", "truncated or malformed"});
  ExpectInputError([&] { ParseModel(Replace(good, "\"version\": 1", "\"version\": 7"), "m.json"); }, {"m.json: version:", "unknown version"});
  ExpectInputError([&] { ParseModel(Replace(good, "\"mean\":29.9", "\"mean\":NaN"), "m.json"); }, {"m.json:", "malformed"});
  ExpectInputError([&] { ParseModel(Replace(good, "\"mean\":29.9", "\"mean\":\"x\""), "m.json"); }, {"m.json: cells[0].stats.f3_open_jaw.mean:", "expected a number"});
  ExpectInputError([&] { ParseModel(Replace(good, "\"sd\":79.1", "\"sd\":-79.1"), "m.json"); }, {"m.json: cells[0].stats.f3_open_jaw.sd:", ">= 0"});
  ExpectInputError([&] { ParseModel(Replace(good, "\"sd\":79.1", "\"sd\":80"), "m.json"); }, {"cells[0].stats.f3_open_jaw.sd:", "sqrt(m2 / (n - 1))"});
  ExpectInputError([&] { ParseModel(Replace(good, "\"n\":8.0,\"sd\":79.1", "\"n\":-1,\"sd\":79.1"), "m.json"); }, {"cells[0].stats.f3_open_jaw.n:", "whole number >= 0"});
  ExpectInputError([&] { ParseModel(Replace(good, "{\"emotion\": \"anger\", \"gender\": \"mixt\"", "{\"emotion\": \"contempt\", \"gender\": \"mixt\""), "m.json"); },
                   {"m.json: cells[0].emotion:", "\"contempt\""});
  ExpectInputError([&] { ParseModel(Replace(good, "\"f3_open_jaw\": {", "\"f3_open_mouth\": {"), "m.json"); }, {"cells[0].stats.f3_open_mouth:", "expected a FAP name"});
  ExpectInputError([&] { ParseModel(Replace(good, "\"format\": \"fapbayes-model\"", "\"format\": \"other\""), "m.json"); }, {"m.json: format:"});
  const std::string paper = test::ReadAll(kRepo + "/models/paper-table2.json");
  ExpectInputError([&] { ParseModel(Replace(paper, "\"sd\":38.0", "\"sd\":0.0"), "p.json"); }, {"p.json: cells[0].stats.f6_stretch_l_cornerlip.sd:", "> 0"});
}

TEST(Model, ShippedCkplusModelHoldsTheReferenceStatistics) {
  const Model m = ReadModel(kRepo + "/models/ckplus-strong.json");
  EXPECT_EQ(m.Emotions().size(), 6u);
  EXPECT_EQ(m.cells().size(), 6u);
  EXPECT_EQ(m.provenance.measurement, "ckplus-reference");
  EXPECT_NE(m.provenance.source.find("CK+"), std::string::npos);
  // The sanity figures of fap-measurement.md.
  const auto& joy = *m.FindCell({Emotion::kJoy, CellGender::kMixt, Intensity::kStrong});
  EXPECT_NEAR(joy[static_cast<std::size_t>(m.Column(12))]->mean, 374, 0.5);
  EXPECT_NEAR(joy[static_cast<std::size_t>(m.Column(12))]->sd, 127, 0.5);
  const auto& surprise = *m.FindCell({Emotion::kSurprise, CellGender::kMixt, Intensity::kStrong});
  EXPECT_NEAR(surprise[static_cast<std::size_t>(m.Column(31))]->mean, 219, 0.5);
  EXPECT_NEAR(surprise[static_cast<std::size_t>(m.Column(35))]->sd, 92, 0.5);
}

TEST(Model, ShippedCkplusModelEqualsAFreshImportOfTheStatistics) {
  FAPBAYES_REQUIRE_SHARED(shared);
  const Model fresh = ImportStatisticsCsv(shared + "/reference/ckplus-fap-statistics.csv", {});
  const Model shipped = ReadModel(kRepo + "/models/ckplus-strong.json");
  ASSERT_EQ(fresh.cells().size(), shipped.cells().size());
  int compared = 0;
  for (const auto& [key, cell] : fresh.cells()) {
    for (std::size_t c = 0; c < cell.size(); ++c) {
      EXPECT_EQ((*shipped.FindCell(key))[c]->mean, cell[c]->mean);
      EXPECT_EQ((*shipped.FindCell(key))[c]->sd, cell[c]->sd);
      ++compared;
    }
  }
  EXPECT_EQ(compared, 6 * 33);
}

// Table 2 of the paper, typed from its text (seed-paper.txt): for each row
// (FAPs sharing it) and intensity, mean and sd for surprise (female, male,
// mixt) then joy (female, male, mixt); absent where the paper has "*".
struct PaperRow {
  std::vector<int> faps;
  const char* intensity;
  std::array<double, 6> mean, sd;
  bool joy_present;
};
const std::vector<PaperRow> kTable2 = {
    {{12, 13}, "mild", {-134, -137, -135, 179, 171, 176}, {120, 133, 125, 83, 81, 82}, true},
    {{12, 13}, "strong", {-501, -446, -481, 351, 365, 356}, {195, 293, 237, 118, 117, 118}, true},
    {{31, 32}, "mild", {100, 115, 106, 0, 0, 0}, {73, 62, 70, 0, 0, 0}, false},
    {{31, 32}, "strong", {220, 235, 225, 0, 0, 0}, {80, 96, 86, 0, 0, 0}, false},
    {{35, 36}, "mild", {73, 72, 73, 0, 0, 0}, {66, 53, 62, 0, 0, 0}, false},
    {{35, 36}, "strong", {136, 100, 123, 0, 0, 0}, {100, 73, 93, 0, 0, 0}, false},
    {{6, 53}, "mild", {-30, -26, -29, 63, 57, 61}, {26, 24, 26, 38, 34, 37}, true},
    {{6, 53}, "strong", {-60, -46, -55, 134, 130, 133}, {40, 30, 37, 50, 49, 50}, true},
    {{59, 60}, "mild", {-133, -124, -129, 233, 231, 232}, {118, 118, 118, 104, 90, 99}, true},
    {{59, 60}, "strong", {-496, -441, -476, 402, 434, 412}, {227, 288, 252, 124, 122, 124}, true},
};

TEST(Model, PaperTable2ModelHoldsEveryNumberOfThePaper) {
  const Model m = ReadModel(kRepo + "/models/paper-table2.json");
  int checked = 0;
  for (const PaperRow& row : kTable2) {
    const Intensity intensity = *ParseIntensity(row.intensity);
    for (int k = 0; k < 6; ++k) {
      const Emotion e = k < 3 ? Emotion::kSurprise : Emotion::kJoy;
      const CellGender g = kCellGenders[static_cast<std::size_t>(k % 3)];
      const Model::Cell* cell = m.FindCell({e, g, intensity});
      ASSERT_NE(cell, nullptr);
      for (int fap : row.faps) {
        const auto& stats = (*cell)[static_cast<std::size_t>(m.Column(fap))];
        if (e == Emotion::kJoy && !row.joy_present) {
          EXPECT_FALSE(stats.has_value()) << "joy " << FapColumnName(fap) << " is * in the paper";
          continue;
        }
        ASSERT_TRUE(stats.has_value()) << FapColumnName(fap);
        EXPECT_EQ(stats->mean, row.mean[static_cast<std::size_t>(k)]) << FapColumnName(fap) << " " << ToString({e, g, intensity});
        EXPECT_EQ(stats->sd, row.sd[static_cast<std::size_t>(k)]) << FapColumnName(fap) << " " << ToString({e, g, intensity});
        EXPECT_EQ(stats->n, 0);
        ++checked;
      }
    }
  }
  EXPECT_EQ(checked, 10 * 2 * 3 + 6 * 2 * 3);  // surprise: 10 rows x 2 FAPs x 3 genders; joy: 6 rows (the others are *)
  // Nothing else: 12 cells (2 emotions x 3 genders x 2 intensities), 10 FAPs each for surprise and 6 for joy.
  EXPECT_EQ(m.cells().size(), 12u);
  for (const auto& [key, cell] : m.cells()) {
    const auto present = std::count_if(cell.begin(), cell.end(), [](const auto& s) { return s.has_value(); });
    EXPECT_EQ(present, key.emotion == Emotion::kSurprise ? 10 : 6) << ToString(key);
  }
}

TEST(Model, ImportRejectsInconsistentRows) {
  TempDir dir;
  const std::string header = "emotion,intensity,gender,fap,name,unit,n,mean,sd\n";
  WriteText(dir / "a.csv", header + "joy,strong,mixt,31,raise_l_i_eyebrow,MNS,5,1,2\n");
  ExpectInputError([&] { ImportStatisticsCsv(dir / "a.csv", {}); }, {dir / "a.csv:2:", "measured in ENS"});
  WriteText(dir / "b.csv", header + "joy,strong,mixt,31,raise_r_i_eyebrow,ENS,5,1,2\n");
  ExpectInputError([&] { ImportStatisticsCsv(dir / "b.csv", {}); }, {dir / "b.csv:2:", "raise_l_i_eyebrow"});
  WriteText(dir / "c.csv", header + "joy,strong,mixt,31,raise_l_i_eyebrow,ENS,5,1,-2\n");
  ExpectInputError([&] { ImportStatisticsCsv(dir / "c.csv", {}); }, {dir / "c.csv:2:", "standard deviation > 0"});
  WriteText(dir / "d.csv", header + "joy,strong,mixt,31,raise_l_i_eyebrow,ENS,5,nan,2\n");
  ExpectInputError([&] { ImportStatisticsCsv(dir / "d.csv", {}); }, {dir / "d.csv:2:", "\"nan\""});
  WriteText(dir / "e.csv", "a,b\n");
  ExpectInputError([&] { ImportStatisticsCsv(dir / "e.csv", {}); }, {dir / "e.csv:1:", "expected the header"});
}

TEST(Model, VariationRangesFollowEquations1And2) {
  const Range b = VariationRange(100, 30, false);
  EXPECT_EQ(b.low, 70);
  EXPECT_EQ(b.high, 130);
  const Range up = VariationRange(20, 50, true);
  EXPECT_EQ(up.low, 0);
  EXPECT_EQ(up.high, 70);
  const Range down = VariationRange(-20, 50, true);
  EXPECT_EQ(down.low, -70);
  EXPECT_EQ(down.high, 0);
}

}  // namespace
}  // namespace fapbayes

namespace fapbayes {
namespace {

// Found by fuzz_model: a number too large for a double ("15e463") made
// nlohmann-json throw out_of_range, which escaped as a crash.
TEST(Model, FuzzRegressionNumberOverflowIsAnInputError) {
  const std::string path = std::string(FAPBAYES_SOURCE_DIR) + "/tests/fuzz/regressions/model-number-overflow.json";
  test::ExpectInputError([&] { ReadModel(path); }, {path, "finite numbers", "number overflow"});
  test::ExpectInputError([] { ParseModel("{\"version\": 1e999}", "m.json"); }, {"m.json", "number overflow"});
  // A provenance with invalid UTF-8 is written (replaced), not thrown on.
  Model m(std::vector<int>{3});
  m.provenance.source = "bad \xff utf-8";
  EXPECT_NE(FormatModel(m).find("bad"), std::string::npos);
}

}  // namespace
}  // namespace fapbayes

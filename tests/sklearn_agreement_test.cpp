// Agreement with scikit-learn's GaussianNB (when python3-sklearn is installed).
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <random>

#include <nlohmann/json.hpp>

#include "classify/naive_bayes.hpp"
#include "measure/fap_table.hpp"
#include "model/train.hpp"
#include "test_util.hpp"

namespace fapbayes {
namespace {

bool HaveSklearn() { return std::system(FAPBAYES_PYTHON " -c 'import sklearn' >/dev/null 2>&1") == 0; }

// A labelled FAP table, one gender and one intensity.
std::vector<FapRow> RandomRows(unsigned seed, int n) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> d(0, 1);
  std::vector<FapRow> rows;
  for (int s = 0; s < n; ++s) {
    const auto e = static_cast<Emotion>(s % 6);
    FapRow row{"r" + std::to_string(s), "s" + std::to_string(s % 17), e, Intensity::kStrong, Gender::kFemale, Reference::kOwnNeutral, Eigen::VectorXd(33)};
    for (int f = 0; f < 33; ++f) row.values[f] = (20.0 + 5 * f) * d(rng) + 40.0 * static_cast<int>(e) * ((f + static_cast<int>(e)) % 3 == 0);
    rows.push_back(row);
  }
  return rows;
}

void WriteTable(const std::string& path, const std::vector<FapRow>& rows) {
  std::ofstream out(path);
  FapTableWriter w(out, Table1Faps(), TableFormat::kCsv, kDefaultTableMeasurement, /*precision=*/0);  // scikit-learn reads the same doubles
  for (const auto& r : rows) w.Write(r);
}

TEST(SklearnAgreement, MeansVariancesPredictionsAndLogPosteriorsEqualGaussianNB) {
  if (!HaveSklearn()) GTEST_SKIP() << "python3-sklearn is not installed (apt-get install python3-sklearn): comparison skipped";
  test::TempDir dir;
  const auto train = RandomRows(1, 240), test_rows = RandomRows(2, 120);
  WriteTable(dir / "train.csv", train);
  WriteTable(dir / "test.csv", test_rows);
  const std::string command = std::string(FAPBAYES_PYTHON) + " " + FAPBAYES_SOURCE_DIR + "/tests/sklearn_gnb.py " + (dir / "train.csv") +
                              " " + (dir / "test.csv") + " " + (dir / "out.json");
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  const auto sk = nlohmann::json::parse(test::ReadAll(dir / "out.json"));

  Trainer t(Table1Faps());
  for (const auto& r : train) t.Add(r.emotion, r.gender, r.intensity, r.values);
  ClassifierOptions o;
  o.variance = VarianceEstimate::kMaximumLikelihood;
  o.trained_priors = true;
  const GaussianNaiveBayes nb(t.Finish({}), o);
  ASSERT_EQ(sk["classes"].size(), 6u);
  for (std::size_t c = 0; c < 6; ++c) {
    const Emotion e = *ParseEmotion(sk["classes"][c].get<std::string>());
    const auto g = nb.ClassGaussians(e, Gender::kFemale, Intensity::kStrong);
    for (int f = 0; f < 33; ++f) {
      EXPECT_NEAR(g.mean[f], sk["theta"][c][static_cast<std::size_t>(f)].get<double>(), 1e-9);
      EXPECT_NEAR(g.variance[f], sk["var"][c][static_cast<std::size_t>(f)].get<double>(), 1e-9 * g.variance[f]);
    }
  }
  double worst = 0;
  for (std::size_t s = 0; s < test_rows.size(); ++s) {
    const Prediction p = nb.Classify(test_rows[s].values, Gender::kFemale, Intensity::kStrong);
    EXPECT_EQ(std::string(Name(p.emotion)), sk["predicted"][s].get<std::string>()) << "sample " << s;
    for (std::size_t c = 0; c < 6; ++c) {
      const Emotion e = *ParseEmotion(sk["classes"][c].get<std::string>());
      const double theirs = sk["log_proba"][s][c].get<double>();
      worst = std::max(worst, std::abs(p.log_posterior[static_cast<int>(e)] - theirs));
      EXPECT_NEAR(p.log_posterior[static_cast<int>(e)], theirs, 1e-6) << "sample " << s << " " << Name(e);
    }
  }
  std::cout << "largest |log-posterior difference| against scikit-learn: " << worst << "\n";
}

TEST(SklearnAgreement, CrossValidationPredictionsEqualGaussianNBPerFold) {
  if (!HaveSklearn()) GTEST_SKIP() << "python3-sklearn is not installed (apt-get install python3-sklearn): comparison skipped";
  test::TempDir dir;
  const std::string repo = FAPBAYES_SOURCE_DIR;
  // Landmark noise makes the classes overlap, so that the comparison means something.
  auto r = test::RunCli({"synth", "--out", dir / "d", "--noise", "2", "--pose", "--per-class", "60", "--subjects", "25", "--gender", "unknown",
                         "--model", repo + "/models/ckplus-strong.json", "--seed", "4"});
  ASSERT_EQ(r.status, 0) << r.err;
  r = test::RunCli({"extract", dir / "d/synthetic-manifest.csv", "-o", dir / "d/faps.csv"});
  ASSERT_EQ(r.status, 0) << r.err;
  r = test::RunCli({"evaluate", dir / "d/faps.csv", "--covariance", "diagonal", "--variance", "ml", "--priors", "trained", "--folds-out", dir / "folds.csv", "--json", dir / "ours.json"});
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string command = std::string(FAPBAYES_PYTHON) + " " + repo + "/tests/sklearn_gnb.py - " + (dir / "d/faps.csv") + " " + (dir / "sk.json") + " " +
                              (dir / "folds.csv");
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  const auto sk = nlohmann::json::parse(test::ReadAll(dir / "sk.json"));
  const auto ours = nlohmann::json::parse(test::ReadAll(dir / "ours.json"));
  std::map<std::string, std::string> predicted;
  for (const auto& p : ours["predictions"]) predicted[p["id"].get<std::string>()] = p["predicted"].get<std::string>();
  ASSERT_EQ(sk["ids"].size(), 360u);
  int same = 0, errors = 0;
  for (std::size_t i = 0; i < sk["ids"].size(); ++i) {
    const std::string id = sk["ids"][i].get<std::string>();
    EXPECT_EQ(predicted[id], sk["predicted"][i].get<std::string>()) << id;
    same += predicted[id] == sk["predicted"][i].get<std::string>();
  }
  for (const auto& p : ours["predictions"]) errors += p["true"] != p["predicted"];
  std::cout << same << " of 360 cross-validated predictions equal scikit-learn's; fapbayes makes " << errors << " errors\n";
  EXPECT_GT(errors, 5);  // the comparison covers hard cases too
}

}  // namespace
}  // namespace fapbayes

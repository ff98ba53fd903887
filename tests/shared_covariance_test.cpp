// The shared-covariance classifier: pooling, OAS shrinkage, marginalisation,
// merging, batches, and its accuracy against the Bayes rate.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <random>
#include <sstream>

#include <Eigen/Cholesky>
#include <nlohmann/json.hpp>

#include "classify/naive_bayes.hpp"
#include "classify/shared_covariance.hpp"
#include "core/text.hpp"
#include "model/import.hpp"
#include "model/model_io.hpp"
#include "model/train.hpp"
#include "mpeg4/faps.hpp"
#include "test_util.hpp"

namespace fapbayes {
namespace {

using test::ExpectInputError;
using test::TempDir;

bool HaveScipy() { return std::system(FAPBAYES_PYTHON " -c 'import scipy, sklearn' >/dev/null 2>&1") == 0; }

// Samples of a Gaussian model with F features: class c has mean means.row(c)
// and every class the covariance mix * mix^T.
struct Drawn {
  std::vector<Eigen::VectorXd> x;
  std::vector<int> label;
};
Drawn Draw(const Eigen::MatrixXd& means, const Eigen::MatrixXd& mix, int per_class, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> z(0, 1);
  Drawn d;
  for (int s = 0; s < per_class * means.rows(); ++s) {
    const int c = s % static_cast<int>(means.rows());
    Eigen::VectorXd v(mix.cols());
    for (Eigen::Index f = 0; f < v.size(); ++f) v[f] = z(rng);
    d.x.push_back(means.row(c).transpose() + mix * v);
    d.label.push_back(c);
  }
  return d;
}

// Correlated features: an equicorrelated block structure, pairs (2k, 2k+1)
// correlated at `r`, scaled by sd f + 5.
Eigen::MatrixXd PairMix(int F, double r) {
  Eigen::MatrixXd cov = Eigen::MatrixXd::Identity(F, F);
  for (int f = 0; f + 1 < F; f += 2) cov(f, f + 1) = cov(f + 1, f) = r;
  Eigen::VectorXd sd(F);
  for (int f = 0; f < F; ++f) sd[f] = f + 5.0;
  cov = sd.asDiagonal() * cov * sd.asDiagonal();
  return Eigen::LLT<Eigen::MatrixXd>(cov).matrixL();
}

std::vector<int> Features(int F) {
  std::vector<int> faps(Table1Faps().begin(), Table1Faps().begin() + F);
  return faps;
}

Model Train(const Drawn& d, int F, std::size_t begin = 0, std::size_t end = std::size_t(-1)) {
  Trainer t(Features(F));
  for (std::size_t s = begin; s < std::min(end, d.x.size()); ++s) t.Add(static_cast<Emotion>(d.label[s]), Gender::kUnknown, Intensity::kStrong, d.x[s]);
  return t.Finish({"test", "2026-12-14", "ckplus-reference", ""});
}

// Bayes rate by Monte Carlo: the classifier with the true parameters
// (equal priors, one covariance: arg-max of the linear discriminants),
// computed here from the true means and covariance, not by the library.
double BayesAccuracy(const Drawn& d, const Eigen::MatrixXd& means, const Eigen::MatrixXd& mix) {
  const Eigen::MatrixXd cov = mix * mix.transpose();
  const Eigen::LLT<Eigen::MatrixXd> llt(cov);
  int right = 0;
  for (std::size_t s = 0; s < d.x.size(); ++s) {
    int best = 0;
    double top = -1e300;
    for (int c = 0; c < means.rows(); ++c) {
      const Eigen::VectorXd diff = d.x[s] - means.row(c).transpose();
      const double score = -0.5 * diff.dot(llt.solve(diff));
      if (score > top) top = score, best = c;
    }
    right += best == d.label[s];
  }
  return static_cast<double>(right) / static_cast<double>(d.x.size());
}

double Accuracy(const Classifier& c, const Drawn& d) {
  int right = 0;
  for (std::size_t s = 0; s < d.x.size(); ++s) right += c.Classify(d.x[s], Gender::kUnknown, Intensity::kStrong).emotion == static_cast<Emotion>(d.label[s]);
  return static_cast<double>(right) / static_cast<double>(d.x.size());
}

Eigen::MatrixXd RandomMeans(int C, int F, double spread, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> z(0, spread);
  Eigen::MatrixXd m(C, F);
  for (int c = 0; c < C; ++c) {
    for (int f = 0; f < F; ++f) m(c, f) = z(rng) * (f + 5.0) / 5.0;
  }
  return m;
}

TEST(SharedCovariance, OasOfAHandComputedCorrelationMatrix) {
  // R = [[1, .5], [.5, 1]], n = 10: alpha = (1 + .25 + .25 + 1) / 4 = 0.625,
  // rho = (0.625 + 1) / (11 * (0.625 - 0.5)) = 1.625 / 1.375 > 1 -> 1.
  Eigen::Matrix2d r;
  r << 1, 0.5, 0.5, 1;
  EXPECT_DOUBLE_EQ(OasShrinkage(r, 10), 1.0);
  // n = 100: 1.625 / (101 * 0.125) = 0.128712871...
  EXPECT_NEAR(OasShrinkage(r, 100), 1.625 / 12.625, 1e-15);
  // Rescaled: variances 4 and 9, covariance 0.5 * 2 * 3 = 3 shrunk by rho.
  PooledCovariance p;
  p.covariance.resize(2, 2);
  p.covariance << 4, 3, 3, 9;
  p.dof = 100;
  const ShrunkCovariance s = ShrinkCovariance(p, 0.0);
  EXPECT_NEAR(s.shrinkage, 1.625 / 12.625, 1e-15);
  EXPECT_NEAR(s.covariance(0, 0), 4, 1e-12);
  EXPECT_NEAR(s.covariance(1, 1), 9, 1e-12);
  EXPECT_NEAR(s.covariance(0, 1), 3 * (1 - 1.625 / 12.625), 1e-12);
}

// Reads the pooled covariance of one reference and intensity straight from
// scatter.csv and cells.csv (a parser of the test's own).
Eigen::MatrixXd PooledFromCsv(const std::string& dir, const std::string& reference, const std::string& intensity, double& dof) {
  std::map<int, int> column;
  for (std::size_t k = 0; k < Table1Faps().size(); ++k) column[Table1Faps()[k]] = static_cast<int>(k);
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(33, 33);
  std::ifstream scatter(dir + "/scatter.csv");
  std::string line;
  std::getline(scatter, line);
  while (std::getline(scatter, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string t; std::getline(ss, t, ',');) f.push_back(t);
    if (f[0] != reference || f[2] != intensity || f[1] == "neutral") continue;
    const int i = column.at(std::stoi(f[4])), j = column.at(std::stoi(f[5]));
    S(i, j) += std::stod(f[6]);
    if (i != j) S(j, i) += std::stod(f[6]);
  }
  std::ifstream cells(dir + "/cells.csv");
  std::getline(cells, line);
  double n = 0, k = 0;
  while (std::getline(cells, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string t; std::getline(ss, t, ',');) f.push_back(t);
    if (f[0] != reference || f[2] != intensity || f[1] == "neutral" || f[4] != "3") continue;
    n += std::stod(f[7]);
    k += 1;
  }
  dof = n - k;
  return S / dof;
}

TEST(SharedCovariance, ShrinkageOfTheCkplus2PooledMatricesMatchesTheReadme) {
  FAPBAYES_REQUIRE_SHARED(shared);
  const std::string dir = shared + "/reference/ckplus-2";
  const std::map<std::pair<std::string, std::string>, double> readme = {
      {{"own-neutral", "strong"}, 0.0459}, {{"own-neutral", "mild"}, 0.0487}, {{"mean-neutral", "strong"}, 0.0350}, {{"mean-neutral", "mild"}, 0.0355}};
  for (const auto& [key, rho] : readme) {
    PooledCovariance p;
    p.covariance = PooledFromCsv(dir, key.first, key.second, p.dof);
    EXPECT_EQ(p.dof, 171);
    EXPECT_NEAR(ShrinkCovariance(p, 0.0).shrinkage, rho, 5e-5) << key.first << " " << key.second;
  }
  // The same through the importer and the classifier (with its floor).
  const Model m = ImportCkplus2(dir, "own-neutral", {});
  const SharedCovarianceBayes shared_nb(m, {});
  EXPECT_NEAR(shared_nb.ShrinkageOf(Intensity::kStrong), 0.0459, 5e-5);
  EXPECT_NEAR(shared_nb.ShrinkageOf(Intensity::kMild), 0.0487, 5e-5);
}

TEST(SharedCovariance, ImporterReproducesTheReadmeFigures) {
  FAPBAYES_REQUIRE_SHARED(shared);
  const Model m = ImportCkplus2(shared + "/reference/ckplus-2", "own-neutral", {});
  const auto stat = [&](Emotion e, Intensity i, int fap) { return *(*m.FindCell({e, CellGender::kMixt, i}))[static_cast<std::size_t>(m.Column(fap))]; };
  EXPECT_EQ(stat(Emotion::kJoy, Intensity::kStrong, 12).n, 31);
  EXPECT_NEAR(stat(Emotion::kJoy, Intensity::kStrong, 12).mean, 372.1284, 1e-4);
  EXPECT_NEAR(stat(Emotion::kJoy, Intensity::kStrong, 12).sd, 133.3030, 1e-3);
  EXPECT_NEAR(stat(Emotion::kJoy, Intensity::kMild, 12).mean, 258.6519, 1e-4);
  EXPECT_NEAR(stat(Emotion::kJoy, Intensity::kMild, 12).sd, 169.7205, 1e-3);
  EXPECT_NEAR(stat(Emotion::kSurprise, Intensity::kStrong, 31).mean, 199.6474, 1e-4);
  EXPECT_NEAR(stat(Emotion::kSurprise, Intensity::kStrong, 31).sd, 93.4282, 1e-3);
  EXPECT_NEAR(stat(Emotion::kSurprise, Intensity::kMild, 31).mean, 123.8462, 1e-4);
  EXPECT_NEAR(stat(Emotion::kSurprise, Intensity::kMild, 31).sd, 68.4128, 1e-3);
  EXPECT_EQ(m.cells().size(), 12u);
  EXPECT_TRUE(m.has_scatter());
  const PooledCovariance p = PoolCovariance(m, Intensity::kStrong, VarianceEstimate::kSample, "m");
  EXPECT_EQ(p.dof, 171);
  const Eigen::Index a = m.Column(12), b = m.Column(13);
  EXPECT_NEAR(p.covariance(a, b) / std::sqrt(p.covariance(a, a) * p.covariance(b, b)), 0.934, 5e-4);
  // The shipped default model is this import.
  const Model shipped = ReadModel(std::string(FAPBAYES_SOURCE_DIR) + "/models/ckplus.json");
  EXPECT_EQ(shipped.faps(), m.faps());
  for (const auto& [key, cell] : m.cells()) {
    ASSERT_NE(shipped.FindScatter(key), nullptr) << ToString(key);
    EXPECT_EQ(*shipped.FindScatter(key), *m.FindScatter(key)) << ToString(key);
    for (std::size_t c = 0; c < cell.size(); ++c) EXPECT_EQ((*shipped.FindCell(key))[c]->mean, cell[c]->mean);
  }
}

TEST(SharedCovariance, LogDensitiesEqualScipyWithTheSameShrunkCovariance) {
  if (!HaveScipy()) GTEST_SKIP() << "python3-scipy or python3-sklearn is not installed (apt-get install python3-scipy python3-sklearn): comparison skipped";
  const int F = 8, C = 4;
  const Eigen::MatrixXd means = RandomMeans(C, F, 3.0, 1);
  const Drawn train = Draw(means, PairMix(F, 0.8), 40, 2);
  const Drawn test = Draw(means, PairMix(F, 0.8), 10, 3);
  ClassifierOptions o;
  o.var_smoothing = 0;  // the reference has no floor (the 1e-12 FAPU^2 minimum stays, far below these variances)
  const SharedCovarianceBayes nb(Train(train, F), o);
  TempDir dir;
  nlohmann::json in;
  in["labels"] = train.label;
  for (const auto& x : train.x) in["train"].push_back(std::vector<double>(x.data(), x.data() + x.size()));
  std::vector<Eigen::VectorXd> rows = test.x;
  rows[3][2] = NAN;                          // one value unavailable
  rows[5][0] = rows[5][1] = rows[5][7] = NAN;  // a correlated pair and another
  for (const auto& x : rows) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index f = 0; f < x.size(); ++f) row.push_back(std::isnan(x[f]) ? nlohmann::json(nullptr) : nlohmann::json(x[f]));
    in["test"].push_back(row);
  }
  test::WriteText(dir / "in.json", in.dump());
  const std::string command = std::string(FAPBAYES_PYTHON) + " " + FAPBAYES_SOURCE_DIR + "/tests/scipy_mvn.py " + (dir / "in.json") + " " + (dir / "out.json");
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  const auto out = nlohmann::json::parse(test::ReadAll(dir / "out.json"));
  EXPECT_NEAR(nb.ShrinkageOf(Intensity::kStrong), out["shrinkage"].get<double>(), 1e-12);
  const Eigen::MatrixXd& sigma = nb.SharedCovarianceOf(Intensity::kStrong);
  for (int a = 0; a < F; ++a) {
    for (int b = 0; b < F; ++b) EXPECT_NEAR(sigma(a, b), out["covariance"][a][b].get<double>(), 1e-9 * std::abs(sigma(a, a)));
  }
  for (std::size_t s = 0; s < rows.size(); ++s) {
    const Prediction p = nb.Classify(rows[s], Gender::kUnknown, Intensity::kStrong);
    // Equal priors: log p(c | x) = logpdf_c - logsumexp over classes.
    Eigen::VectorXd lp(C);
    for (int c = 0; c < C; ++c) lp[c] = out["logpdf"][s][c].get<double>();
    const double norm = LogSumExp(lp);
    for (int c = 0; c < C; ++c) {
      const double expected = lp[c] - norm;
      EXPECT_NEAR(p.log_posterior[static_cast<std::size_t>(c)], expected, 1e-9 * std::max(1.0, std::abs(expected))) << "row " << s << " class " << c;
    }
  }
}

// Training accumulates scatter in blocks of 64 rows: with many blocks per
// cell, the result equals the two-pass sum of (x - mean)(x - mean)^T computed here.
TEST(SharedCovariance, TrainedScatterEqualsTheTwoPassSum) {
  const int F = 5;
  const Eigen::MatrixXd means = RandomMeans(1, F, 50.0, 21);
  const Drawn d = Draw(means, PairMix(F, 0.7), 333, 22);  // 333 rows of one class: 5 full blocks and a part
  Drawn shifted = d;
  for (std::size_t s = 0; s < d.x.size(); ++s) shifted.x[s] += Eigen::VectorXd::Constant(F, s < 150 ? 40.0 : -25.0);  // block means differ
  const Model m = Train(shifted, F);
  Eigen::VectorXd mean = Eigen::VectorXd::Zero(F);
  for (const auto& x : shifted.x) mean += x;
  mean /= static_cast<double>(shifted.x.size());
  Eigen::MatrixXd expected = Eigen::MatrixXd::Zero(F, F);
  for (const auto& x : shifted.x) expected += (x - mean) * (x - mean).transpose();
  const CellKey key{Emotion::kAnger, CellGender::kMixt, Intensity::kStrong};
  ASSERT_NE(m.FindScatter(key), nullptr);
  EXPECT_LT((*m.FindScatter(key) - expected).cwiseAbs().maxCoeff(), 1e-9 * expected.cwiseAbs().maxCoeff());
  for (int f = 0; f < F; ++f) {
    EXPECT_NEAR((*m.FindCell(key))[static_cast<std::size_t>(f)]->mean, mean[f], 1e-9 * std::abs(mean[f]) + 1e-9);
    EXPECT_NEAR((*m.FindCell(key))[static_cast<std::size_t>(f)]->m2, expected(f, f), 1e-9 * expected(f, f));
  }
}

TEST(SharedCovariance, MergingTwoHalvesEqualsTrainingOnAll) {
  const int F = 12;
  const Eigen::MatrixXd means = RandomMeans(6, F, 2.0, 4);
  const Drawn d = Draw(means, PairMix(F, 0.7), 50, 5);
  const Model a = Train(d, F, 0, 137), b = Train(d, F, 137), all = Train(d, F);
  const Model merged = MergeModels(a, b, "a", "b");
  ASSERT_TRUE(merged.has_scatter());
  for (const auto& [key, cell] : all.cells()) {
    const Eigen::MatrixXd& s = *all.FindScatter(key);
    EXPECT_LT((*merged.FindScatter(key) - s).cwiseAbs().maxCoeff(), 1e-9 * s.cwiseAbs().maxCoeff()) << ToString(key);
    for (std::size_t c = 0; c < cell.size(); ++c) EXPECT_NEAR((*merged.FindCell(key))[c]->mean, cell[c]->mean, 1e-9);
  }
  const SharedCovarianceBayes x(merged, {}), y(all, {});
  EXPECT_NEAR(x.ShrinkageOf(Intensity::kStrong), y.ShrinkageOf(Intensity::kStrong), 1e-9);
  for (std::size_t s = 0; s < d.x.size(); s += 7) {
    const Prediction p = x.Classify(d.x[s], Gender::kUnknown, Intensity::kStrong), q = y.Classify(d.x[s], Gender::kUnknown, Intensity::kStrong);
    EXPECT_EQ(p.emotion, q.emotion);
    for (std::size_t e = 0; e < kNumExpressions; ++e) EXPECT_NEAR(p.log_posterior[e], q.log_posterior[e], 1e-9 * std::max(1.0, std::abs(q.log_posterior[e])));
  }
  // A cell only one side has a scatter for loses it; the model is then diagonal only.
  Model no_scatter = b;
  no_scatter.ClearScatters();
  EXPECT_FALSE(MergeModels(a, no_scatter, "a", "b").has_scatter());
}

TEST(SharedCovariance, ReachesTheBayesRateOnCorrelatedDataWhereNaiveBayesFallsShort) {
  const int F = 10;
  const Eigen::MatrixXd means = RandomMeans(6, F, 1.2, 6), mix = PairMix(F, 0.9);
  const Drawn train = Draw(means, mix, 400, 7), test = Draw(means, mix, 500, 8);
  const Model m = Train(train, F);
  const double bayes = BayesAccuracy(test, means, mix);
  const double shared = Accuracy(SharedCovarianceBayes(m, {}), test), diagonal = Accuracy(GaussianNaiveBayes(m, {}), test);
  EXPECT_GT(shared, bayes - 0.02) << "Bayes " << bayes << ", shared " << shared;
  EXPECT_LT(diagonal, shared - 0.05) << "Bayes " << bayes << ", shared " << shared << ", diagonal " << diagonal;
  // Independent features: both are near the Bayes rate.
  const Eigen::MatrixXd independent = PairMix(F, 0.0);
  const Drawn train0 = Draw(means, independent, 400, 9), test0 = Draw(means, independent, 500, 10);
  const Model m0 = Train(train0, F);
  const double bayes0 = BayesAccuracy(test0, means, independent);
  EXPECT_NEAR(Accuracy(SharedCovarianceBayes(m0, {}), test0), bayes0, 0.02);
  EXPECT_NEAR(Accuracy(GaussianNaiveBayes(m0, {}), test0), bayes0, 0.02);
  // Picked by default for a model with scatter matrices; diagonal on request.
  EXPECT_EQ(MakeClassifier(m, {})->covariance(), Covariance::kShared);
  ClassifierOptions diag;
  diag.covariance = Covariance::kDiagonal;
  EXPECT_EQ(MakeClassifier(m, diag)->covariance(), Covariance::kDiagonal);
}

// Six classes and seven (neutral too): the row-major kernel has a variant for each.
class SharedBatches : public ::testing::TestWithParam<int> {};

TEST_P(SharedBatches, EqualOneByOneWithTailsNanRowsGendersAndMixtures) {
  const int F = 33;
  Trainer t(Table1Faps());
  const Eigen::MatrixXd means = RandomMeans(GetParam(), F, 2.0, 11);
  const Drawn d = Draw(means, PairMix(F, 0.6), 60, 12);
  for (std::size_t s = 0; s < d.x.size(); ++s) {
    const bool female = (s / 6) % 2 == 1;  // every class has both genders
    t.Add(static_cast<Emotion>(d.label[s]), female ? Gender::kFemale : Gender::kMale, (s / 12) % 3 ? Intensity::kStrong : Intensity::kMild,
          d.x[s] + Eigen::VectorXd::Constant(F, female ? 3.0 : -3.0));
  }
  const Model m = t.Finish({});
  ASSERT_TRUE(m.has_scatter());
  const SharedCovarianceBayes nb(m, {});
  ASSERT_EQ(nb.classes().size(), static_cast<std::size_t>(GetParam()));
  Eigen::MatrixXd X(2 * 16384 + 37, F);  // two whole blocks of the threaded kernel and a tail
  for (Eigen::Index r = 0; r < X.rows(); ++r) X.row(r) = d.x[static_cast<std::size_t>(r) % d.x.size()].transpose();
  X(0, 4) = NAN;
  X(20000, 0) = X(20000, 1) = NAN;
  X(X.rows() - 1, 30) = NAN;
  for (Gender g : {Gender::kFemale, Gender::kMale, Gender::kUnknown}) {
    for (Intensity i : {Intensity::kMild, Intensity::kStrong, Intensity::kUnknown}) {
      std::vector<Prediction> batch;
      nb.ClassifyBatch(X, g, i, batch);
      const std::vector<Emotion> labels = nb.PredictBatch(X, g, i);
      int mismatches = 0;
      for (Eigen::Index r = 0; r < X.rows(); ++r) {
        const Prediction one = nb.Classify(X.row(r).transpose(), g, i);
        const Prediction& b = batch[static_cast<std::size_t>(r)];
        mismatches += one.emotion != b.emotion || one.intensity != b.intensity || labels[static_cast<std::size_t>(r)] != one.emotion;
        for (std::size_t e = 0; e < kNumEmotions; ++e) {
          mismatches += std::abs(one.log_posterior[e] - b.log_posterior[e]) > 1e-9 * std::max(1.0, std::abs(one.log_posterior[e]));
        }
      }
      EXPECT_EQ(mismatches, 0) << Name(g) << " " << Name(i);
      // The same samples in row-major memory (a C-order numpy array), read in place: the same results.
      const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> R = X;
      const Eigen::Map<const Eigen::MatrixXd, 0, Eigen::Stride<Eigen::Dynamic, Eigen::Dynamic>> view(R.data(), R.rows(), R.cols(),
                                                                                                   Eigen::Stride<Eigen::Dynamic, Eigen::Dynamic>(1, F));
      std::vector<Prediction> from_rows;
      nb.ClassifyBatch(view, g, i, from_rows);
      const std::vector<Emotion> row_labels = nb.PredictBatch(view, g, i);
      int row_mismatches = 0;
      for (Eigen::Index r = 0; r < X.rows(); ++r) {
        const Prediction& a = from_rows[static_cast<std::size_t>(r)];
        const Prediction& b = batch[static_cast<std::size_t>(r)];
        row_mismatches += a.emotion != b.emotion || row_labels[static_cast<std::size_t>(r)] != labels[static_cast<std::size_t>(r)];
        for (std::size_t e = 0; e < kNumEmotions; ++e) {
          row_mismatches += std::abs(a.log_posterior[e] - b.log_posterior[e]) > 1e-9 * std::max(1.0, std::abs(b.log_posterior[e]));
        }
      }
      EXPECT_EQ(row_mismatches, 0) << "row-major " << Name(g) << " " << Name(i);
    }
  }
  // Gender cells are used: male and female means differ by 6 on every FAP.
  const Eigen::MatrixXd gap = nb.ClassMeans(Gender::kFemale, Intensity::kStrong) - nb.ClassMeans(Gender::kMale, Intensity::kStrong);
  EXPECT_NEAR(gap.mean(), 6.0, 1.0);
  for (std::size_t c = 0; c < 6; ++c) {  // the emotions (neutral has no strong cell)
    const auto& female = *m.FindCell({static_cast<Emotion>(c), CellGender::kFemale, Intensity::kStrong});
    const auto& mixt = *m.FindCell({static_cast<Emotion>(c), CellGender::kMixt, Intensity::kStrong});
    for (int f = 0; f < F; ++f) {
      EXPECT_EQ(nb.ClassMeans(Gender::kFemale, Intensity::kStrong)(static_cast<Eigen::Index>(c), f), female[static_cast<std::size_t>(f)]->mean);
      EXPECT_EQ(nb.ClassMeans(Gender::kUnknown, Intensity::kStrong)(static_cast<Eigen::Index>(c), f), mixt[static_cast<std::size_t>(f)]->mean);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Classes, SharedBatches, ::testing::Values(6, 7));

TEST(SharedCovariance, ModelsWithoutScatterAreDiagonalOnly) {
  const Model paper = ReadModel(std::string(FAPBAYES_SOURCE_DIR) + "/models/paper-table2.json");
  EXPECT_FALSE(paper.has_scatter());
  EXPECT_EQ(MakeClassifier(paper, {})->covariance(), Covariance::kDiagonal);
  ClassifierOptions o;
  o.covariance = Covariance::kShared;
  ExpectInputError([&] { MakeClassifier(paper, o, "paper.json"); }, {"paper.json", "no scatter matrices", "diagonal"});
}

// One policy for unavailable values (train.hpp), the command line's and Python's:
// with scatter matrices a row with NaN is left out whole, counted; without, every value counts.
TEST(SharedCovariance, ARowWithAnUnavailableFapIsLeftOutOfAModelWithScatterAndCounted) {
  // Two complete rows and one that lacks FAP 31.
  const auto add = [](Trainer& t, double third) {
    t.Add(Emotion::kJoy, Gender::kFemale, Intensity::kStrong, Eigen::Vector2d(1, 2));
    t.Add(Emotion::kJoy, Gender::kFemale, Intensity::kStrong, Eigen::Vector2d(3, 6));
    t.Add(Emotion::kJoy, Gender::kFemale, Intensity::kStrong, Eigen::Vector2d(third, NAN));
  };
  Trainer t({3, 31});
  add(t, 100);
  EXPECT_EQ(t.incomplete(), 1u);
  EXPECT_EQ(t.left_out(), 1u);
  EXPECT_EQ(t.added(), 2u);
  const Model m = t.Finish({});
  ASSERT_TRUE(m.has_scatter());  // one NaN no longer turns the model diagonal-only
  for (CellGender g : {CellGender::kFemale, CellGender::kMixt}) {
    const CellKey key{Emotion::kJoy, g, Intensity::kStrong};
    ASSERT_NE(m.FindCell(key), nullptr);
    EXPECT_EQ((*m.FindCell(key))[0]->n, 2);
    EXPECT_EQ((*m.FindCell(key))[0]->mean, 2.0);  // (1 + 3) / 2: the 100 of the incomplete row is not in it
    EXPECT_EQ((*m.FindScatter(key))(0, 1), (1 - 2.0) * (2 - 4.0) + (3 - 2.0) * (6 - 4.0));
  }
  EXPECT_EQ(m.counts().at({Emotion::kJoy, Intensity::kStrong}), 2.0);

  Trainer diagonal({3, 31}, /*with_scatter=*/false);
  add(diagonal, 101);
  EXPECT_EQ(diagonal.incomplete(), 1u);
  EXPECT_EQ(diagonal.left_out(), 0u);
  EXPECT_EQ(diagonal.added(), 3u);
  const Model d = diagonal.Finish({});
  const Model::Cell& cell = *d.FindCell({Emotion::kJoy, CellGender::kMixt, Intensity::kStrong});
  EXPECT_EQ(cell[0]->n, 3);
  EXPECT_EQ(cell[0]->mean, 35.0);  // (1 + 3 + 101) / 3
  EXPECT_EQ(cell[1]->n, 2);
  EXPECT_EQ(cell[1]->mean, 4.0);
  EXPECT_FALSE(d.has_scatter());
}

TEST(SharedCovariance, ScatterIsWrittenReadAndCheckedOnLoad) {
  TempDir dir;
  Trainer t({3, 31, 12});
  std::mt19937_64 rng(3);
  std::normal_distribution<double> z(0, 10);
  for (int s = 0; s < 40; ++s) {
    const double a = z(rng);
    t.Add(static_cast<Emotion>(s % 2), Gender::kUnknown, Intensity::kStrong, Eigen::Vector3d(a, a + z(rng), z(rng)));
  }
  const Model m = t.Finish({"t", "2026-12-14", "ckplus-reference", ""});
  WriteModel(m, dir / "m.json");
  const Model back = ReadModel(dir / "m.json");
  ASSERT_TRUE(back.has_scatter());
  for (const auto& [key, cell] : m.cells()) EXPECT_EQ(*back.FindScatter(key), *m.FindScatter(key));
  const std::string text = test::ReadAll(dir / "m.json");
  // Hand-edited files: find the first scatter row of the first cell and break it.
  const std::size_t at = text.find("\"scatter\": [\n      [") + std::string("\"scatter\": [\n      [").size();
  const std::size_t comma = text.find(',', at);
  const std::string first = text.substr(at, comma - at);
  const auto with_first = [&](const std::string& v) { return text.substr(0, at) + v + text.substr(comma); };
  test::WriteText(dir / "diag.json", with_first(FormatNumber(std::stod(first) * 1.001)));
  ExpectInputError([&] { ReadModel(dir / "diag.json"); }, {"diag.json", "cells[0].scatter[0][0]", "must equal m2"});
  test::WriteText(dir / "neg.json", with_first("-1e9"));
  ExpectInputError([&] { ReadModel(dir / "neg.json"); }, {"neg.json", "cells[0].scatter[0][0]"});
  const std::size_t row_end = text.find(']', at);
  test::WriteText(dir / "short.json", text.substr(0, comma) + text.substr(row_end));
  ExpectInputError([&] { ReadModel(dir / "short.json"); }, {"short.json", "cells[0].scatter[0]", "expected 3 numbers"});
  // A pooled matrix that is not positive semi-definite: an off-diagonal entry far beyond the variances.
  const std::size_t second = text.find(',', comma + 1);
  test::WriteText(dir / "psd.json", text.substr(0, comma + 1) + "1e12" + text.substr(second));
  ExpectInputError([&] { ReadModel(dir / "psd.json"); }, {"psd.json", "strong cells", "anger/mixt/strong", "not positive semi-definite"});
  // Version 1 files (no scatter) still load; a scatter in a version 1 file does not.
  const Model v1 = ReadModel(std::string(FAPBAYES_SOURCE_DIR) + "/models/ckplus-strong.json");
  EXPECT_FALSE(v1.has_scatter());
  std::string old = text;
  old.replace(old.find("\"version\": 2"), 12, "\"version\": 1");
  test::WriteText(dir / "old.json", old);
  ExpectInputError([&] { ReadModel(dir / "old.json"); }, {"old.json", "scatter matrices need version 2"});
}

}  // namespace
}  // namespace fapbayes

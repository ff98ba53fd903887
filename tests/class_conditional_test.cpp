// The seam between the Bayes classifier and its observation models
// (classify/class_conditional.hpp): a test double of an observation model,
// with log-likelihoods typed in by hand, checks what the classifier alone
// owns (priors, the intensity mixture, normalisation, batches, the exact
// path for rows with unavailable values); and the real observation models'
// lookups refuse keys they have no table of.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "classify/classifier.hpp"
#include "classify/naive_bayes.hpp"
#include "classify/shared_covariance.hpp"
#include "core/error.hpp"
#include "model/model.hpp"

namespace fapbayes {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kNegInf = -std::numeric_limits<double>::infinity();

// Two classes (joy, sadness), one FAP, cells at mild and strong; counts:
// joy mild 1, strong 3; sadness mild 2, strong 2 (uniform priors unless trained).
Model TwoIntensityModel() {
  Model m(std::vector<int>{3});
  const auto cell = [&](Emotion e, Intensity i, double n) {
    m.SetStats({e, CellGender::kMixt, i}, 0, FapStats::FromMeanSd(n < 2 ? 2 : n, 0.0, 1.0));
    m.SetCount(e, i, n);
  };
  cell(Emotion::kJoy, Intensity::kMild, 1);
  cell(Emotion::kJoy, Intensity::kStrong, 3);
  cell(Emotion::kSadness, Intensity::kMild, 2);
  cell(Emotion::kSadness, Intensity::kStrong, 2);
  return m;
}

// log p(x | c, i) = -(x - m_ic)^2 / 2 + k_ic, typed here; joy is class 0, sadness 1.
// A NaN x is "unavailable": LogLikelihoods gives k_ic (the exact marginal of
// this double), ScoreBlock a NaN, so that only the classifier's exact path
// gets it right. With common_dropped, ScoreBlock adds garbage common to the
// classes of a row, different per intensity: harmless at one intensity,
// wrong in a mixture.
class TableDouble final : public ClassConditional {
 public:
  static constexpr double m[2][2] = {{0.0, 1.0}, {2.0, -1.0}};  // [mild, strong][joy, sadness]
  static constexpr double k[2][2] = {{-1.0, -2.0}, {-3.0, -0.5}};
  Covariance covariance() const override { return Covariance::kDiagonal; }
  std::string Description() const override { return "table double"; }
  Eigen::VectorXd LogLikelihoods(CellGender, Intensity i, const Eigen::VectorXd& x) const override {
    ++single_calls;
    const int a = i == Intensity::kMild ? 0 : 1;
    Eigen::VectorXd ll(2);
    for (int c = 0; c < 2; ++c) ll[c] = std::isnan(x[0]) ? k[a][c] : -0.5 * (x[0] - m[a][c]) * (x[0] - m[a][c]) + k[a][c];
    return ll;
  }
  void ScoreBlock(const SampleMatrix& X, Eigen::Index r0, Eigen::Index rows, CellGender, Intensity i, bool common_dropped, const double* offset,
                  double* out, Eigen::Index ld) const override {
    const int a = i == Intensity::kMild ? 0 : 1;
    for (Eigen::Index n = 0; n < rows; ++n) {
      const double x = X(r0 + n, 0);
      const double garbage = common_dropped ? 100.0 * (a + 1) + static_cast<double>((r0 + n) % 97) : 0.0;
      for (int c = 0; c < 2; ++c) out[c * ld + n] = -0.5 * (x - m[a][c]) * (x - m[a][c]) + k[a][c] + garbage + offset[c];
    }
  }
  mutable std::atomic<int> single_calls{0};
};

Classifier WithDouble(const Model& model, std::shared_ptr<TableDouble> d, ClassifierOptions o = {}) { return Classifier(model, std::move(d), o, "double"); }

double Posterior(const Prediction& p, Emotion e) { return p.posterior[static_cast<std::size_t>(e)]; }

TEST(ClassConditionalSeam, UnknownIntensityIsTheCountWeightedMixtureOfTheDoublesLikelihoods) {
  const auto d = std::make_shared<TableDouble>();
  const Classifier c = WithDouble(TwoIntensityModel(), d);
  for (double x : {-2.0, 0.0, 0.7, 1.5, 3.0}) {
    // By hand: joy weighs mild 1/4, strong 3/4; sadness 1/2 and 1/2; priors 1/2 each (they cancel).
    const double jm = 0.25 * std::exp(-0.5 * x * x - 1.0), js = 0.75 * std::exp(-0.5 * (x - 2) * (x - 2) - 3.0);
    const double sm = 0.5 * std::exp(-0.5 * (x - 1) * (x - 1) - 2.0), ss = 0.5 * std::exp(-0.5 * (x + 1) * (x + 1) - 0.5);
    const double joy = jm + js, sad = sm + ss;
    const Prediction p = c.Classify(Eigen::VectorXd::Constant(1, x), Gender::kUnknown, Intensity::kUnknown);
    EXPECT_NEAR(Posterior(p, Emotion::kJoy), joy / (joy + sad), 1e-12) << x;
    EXPECT_NEAR(Posterior(p, Emotion::kSadness), sad / (joy + sad), 1e-12) << x;
    EXPECT_NEAR(p.log_posterior[static_cast<std::size_t>(Emotion::kSadness)], std::log(sad / (joy + sad)), 1e-9) << x;
    EXPECT_EQ(Posterior(p, Emotion::kAnger), 0.0);
    EXPECT_EQ(p.emotion, joy > sad ? Emotion::kJoy : Emotion::kSadness) << x;
    const bool joy_best = joy > sad;
    EXPECT_EQ(p.intensity, (joy_best ? jm > js : sm > ss) ? Intensity::kMild : Intensity::kStrong) << x;
  }
}

TEST(ClassConditionalSeam, TrainedPriorsAreTheCountsPerEmotion) {
  ClassifierOptions o;
  o.trained_priors = true;
  const Classifier c = WithDouble(TwoIntensityModel(), std::make_shared<TableDouble>(), o);
  // Joy 4 of 8 samples, sadness 4 of 8: equal here; the strong-only case below is 3 against 2.
  EXPECT_NEAR(c.log_prior(Emotion::kJoy), std::log(0.5), 1e-15);
  const double x = 0.3;
  const Prediction p = c.Classify(Eigen::VectorXd::Constant(1, x), Gender::kUnknown, Intensity::kStrong);
  // Strong given: joy 3/8 prior is not used, the emotion priors are: 4/8 and 4/8; no intensity weights.
  const double joy = 0.5 * std::exp(-0.5 * (x - 2) * (x - 2) - 3.0), sad = 0.5 * std::exp(-0.5 * (x + 1) * (x + 1) - 0.5);
  EXPECT_NEAR(Posterior(p, Emotion::kJoy), joy / (joy + sad), 1e-12);
  EXPECT_EQ(p.intensity, Intensity::kStrong);

  Model unequal = TwoIntensityModel();
  unequal.SetCount(Emotion::kSadness, Intensity::kMild, 0);  // sadness 2 of 6 samples, joy 4 of 6
  const Classifier u = WithDouble(unequal, std::make_shared<TableDouble>(), o);
  EXPECT_NEAR(u.log_prior(Emotion::kJoy), std::log(4.0 / 6.0), 1e-15);
  EXPECT_NEAR(u.log_prior(Emotion::kSadness), std::log(2.0 / 6.0), 1e-15);
}

TEST(ClassConditionalSeam, BatchesEqualSingleRowsAcrossBlocksTasksAndBothIntensityPaths) {
  const auto d = std::make_shared<TableDouble>();
  const Classifier c = WithDouble(TwoIntensityModel(), d);
  // More rows than two tasks of 16384, so the batch runs on every core and
  // crosses task and block boundaries at rows no block size divides.
  const Eigen::Index N = 40009;
  Eigen::MatrixXd X(N, 1);
  for (Eigen::Index r = 0; r < N; ++r) X(r, 0) = -3.0 + 6.0 * static_cast<double>((r * 7919) % 1000) / 1000.0;
  for (Intensity i : {Intensity::kUnknown, Intensity::kMild, Intensity::kStrong}) {
    std::vector<Prediction> batch;
    c.ClassifyBatch(X, Gender::kUnknown, i, batch);
    const std::vector<Emotion> labels = c.PredictBatch(X, Gender::kUnknown, i);
    ASSERT_EQ(batch.size(), static_cast<std::size_t>(N));
    ASSERT_EQ(labels.size(), static_cast<std::size_t>(N));
    for (Eigen::Index r = 0; r < N; r += 1) {
      const Prediction one = c.Classify(X.row(r).transpose(), Gender::kUnknown, i);
      const auto k = static_cast<std::size_t>(r);
      ASSERT_EQ(batch[k].emotion, one.emotion) << Name(i) << " row " << r;
      ASSERT_EQ(labels[k], one.emotion) << Name(i) << " row " << r;
      ASSERT_EQ(batch[k].intensity, one.intensity) << Name(i) << " row " << r;
      ASSERT_NEAR(Posterior(batch[k], Emotion::kJoy), Posterior(one, Emotion::kJoy), 1e-12) << Name(i) << " row " << r;
    }
  }
}

TEST(ClassConditionalSeam, RowsWithUnavailableValuesTakeTheExactPathAndOnlyThose) {
  const auto d = std::make_shared<TableDouble>();
  const Classifier c = WithDouble(TwoIntensityModel(), d);
  Eigen::MatrixXd X(20, 1);
  for (Eigen::Index r = 0; r < 20; ++r) X(r, 0) = r % 7 == 3 ? kNan : 0.1 * static_cast<double>(r);
  for (Intensity i : {Intensity::kUnknown, Intensity::kStrong}) {
    d->single_calls = 0;
    std::vector<Prediction> batch;
    c.ClassifyBatch(X, Gender::kUnknown, i, batch);
    // Rows 3, 10, 17 are NaN: one LogLikelihoods call per intensity scored for each.
    EXPECT_EQ(d->single_calls.load(), 3 * (i == Intensity::kUnknown ? 2 : 1)) << Name(i);
    // The marginal of the double is k: at strong, joy e^-3 against sadness e^-0.5.
    const Prediction& p = batch[3];
    if (i == Intensity::kStrong) {
      EXPECT_NEAR(Posterior(p, Emotion::kJoy), std::exp(-3.0) / (std::exp(-3.0) + std::exp(-0.5)), 1e-12);
    } else {
      const double joy = 0.25 * std::exp(-1.0) + 0.75 * std::exp(-3.0), sad = 0.5 * std::exp(-2.0) + 0.5 * std::exp(-0.5);
      EXPECT_NEAR(Posterior(p, Emotion::kJoy), joy / (joy + sad), 1e-12);
    }
    EXPECT_EQ(c.PredictBatch(X, Gender::kUnknown, i)[10], Emotion::kSadness);
  }
}

// A double whose every class scores -inf: nothing can score the sample.
class NothingScores final : public ClassConditional {
 public:
  Covariance covariance() const override { return Covariance::kDiagonal; }
  std::string Description() const override { return "nothing"; }
  Eigen::VectorXd LogLikelihoods(CellGender, Intensity, const Eigen::VectorXd&) const override { return Eigen::VectorXd::Constant(2, kNegInf); }
  void ScoreBlock(const SampleMatrix&, Eigen::Index, Eigen::Index rows, CellGender, Intensity, bool, const double*, double* out, Eigen::Index ld) const override {
    for (int c = 0; c < 2; ++c) std::fill(out + c * ld, out + c * ld + rows, kNegInf);
  }
};

TEST(ClassConditionalSeam, ASampleNoClassCanScoreIsAnInputErrorNamingTheModel) {
  const Classifier c(TwoIntensityModel(), std::make_shared<NothingScores>(), {}, "nothing.json");
  try {
    c.Classify(Eigen::VectorXd::Constant(1, 0.0), Gender::kUnknown, Intensity::kStrong);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("nothing.json"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("no class of the model can score"), std::string::npos) << e.what();
  }
  std::vector<Prediction> out;
  EXPECT_THROW(c.ClassifyBatch(Eigen::MatrixXd::Zero(3, 1), Gender::kUnknown, Intensity::kStrong, out), InputError);
  EXPECT_THROW(Classifier(TwoIntensityModel(), nullptr, {}), std::invalid_argument);
}

// The lookups of the real observation models: keys without a table are
// std::invalid_argument (they were a stack-buffer read and a bad_alloc).
TEST(ClassConditionalSeam, LookupsOfIntensitiesAndClassesWithoutTablesThrowInvalidArgument) {
  Model m(std::vector<int>{3, 4});
  for (Emotion e : {Emotion::kJoy, Emotion::kSadness}) {
    for (int f = 0; f < 2; ++f) m.SetStats({e, CellGender::kMixt, Intensity::kStrong}, f, FapStats::FromMeanSd(5, e == Emotion::kJoy ? 1.0 : -1.0, 1.0));
    m.SetScatter({e, CellGender::kMixt, Intensity::kStrong}, 4.0 * Eigen::MatrixXd::Identity(2, 2));
    m.SetCount(e, Intensity::kStrong, 5);
  }
  const SharedCovarianceBayes shared(m, {});
  for (Intensity i : {Intensity::kUnknown, Intensity::kNone, Intensity::kMild}) {
    EXPECT_THROW(shared.ShrinkageOf(i), std::invalid_argument) << Name(i);
    EXPECT_THROW(shared.SharedCovarianceOf(i), std::invalid_argument) << Name(i);
    EXPECT_THROW(shared.ClassMeans(Gender::kUnknown, i), std::invalid_argument) << Name(i);
    EXPECT_THROW(shared.observation().LogLikelihoods(CellGender::kMixt, i, Eigen::VectorXd::Zero(2)), std::invalid_argument) << Name(i);
  }
  EXPECT_NO_THROW(shared.ShrinkageOf(Intensity::kStrong));
  const GaussianNaiveBayes nb(m, {});
  for (Intensity i : {Intensity::kUnknown, Intensity::kNone, Intensity::kMild}) {
    EXPECT_THROW(nb.ClassGaussians(Emotion::kJoy, Gender::kUnknown, i), std::invalid_argument) << Name(i);
  }
  EXPECT_THROW(nb.ClassGaussians(Emotion::kAnger, Gender::kUnknown, Intensity::kStrong), std::invalid_argument);
  EXPECT_EQ(nb.ClassGaussians(Emotion::kJoy, Gender::kUnknown, Intensity::kStrong).mean[1], 1.0);
  EXPECT_THROW(nb.LogIntensityWeight(Emotion::kAnger, Intensity::kStrong), std::invalid_argument);
  EXPECT_THROW(nb.LogIntensityWeight(Emotion::kJoy, Intensity::kUnknown), std::invalid_argument);
  EXPECT_EQ(nb.LogIntensityWeight(Emotion::kJoy, Intensity::kStrong), 0.0);
  EXPECT_EQ(nb.LogIntensityWeight(Emotion::kJoy, Intensity::kMild), kNegInf);
  // The user-facing path stays an InputError naming the model.
  EXPECT_THROW(nb.Classify(Eigen::VectorXd::Zero(2), Gender::kUnknown, Intensity::kMild), InputError);
}

// One reading of the classifier's settings for the CLI and Python: each bad
// value names its setting (the front end turns it into its own option).
TEST(ClassifierSettings, OneParserNamesTheSettingOfABadValue) {
  const ClassifierOptions o = ParseClassifierOptions("diagonal", "trained", 1e-6, "ml");
  EXPECT_EQ(o.covariance, Covariance::kDiagonal);
  EXPECT_TRUE(o.trained_priors);
  EXPECT_EQ(o.var_smoothing, 1e-6);
  EXPECT_EQ(o.variance, VarianceEstimate::kMaximumLikelihood);
  EXPECT_FALSE(ParseClassifierOptions("", "uniform", 0, "sample").covariance.has_value());
  const auto setting_of = [](std::string_view c, std::string_view p, double v, std::string_view var) {
    try {
      ParseClassifierOptions(c, p, v, var);
    } catch (const SettingError& e) {
      return e.setting + ": " + e.what();
    }
    return std::string("no error");
  };
  EXPECT_EQ(setting_of("full", "uniform", 0, "sample"), "covariance: expected shared, diagonal or rda, found 'full'");
  EXPECT_EQ(setting_of("", "flat", 0, "sample"), "priors: expected uniform or trained, found 'flat'");
  EXPECT_EQ(setting_of("", "uniform", -1, "sample"), "var_smoothing: expected a finite number >= 0, found -1");
  EXPECT_EQ(setting_of("", "uniform", std::numeric_limits<double>::infinity(), "sample"), "var_smoothing: expected a finite number >= 0, found inf");
  EXPECT_EQ(setting_of("", "uniform", kNan, "sample"), "var_smoothing: expected a finite number >= 0, found nan");
  EXPECT_EQ(setting_of("", "uniform", 0, "mle"), "variance: expected sample or ml, found 'mle'");
}

}  // namespace
}  // namespace fapbayes

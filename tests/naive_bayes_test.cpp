#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <random>

#include "classify/classifier.hpp"
#include "classify/naive_bayes.hpp"
#include "model/model_io.hpp"
#include "model/train.hpp"
#include "test_util.hpp"

namespace fapbayes {
namespace {

using test::ExpectInputError;

double LogNormal(double x, double m, double sd) { return -0.5 * std::log(2 * M_PI * sd * sd) - 0.5 * (x - m) * (x - m) / (sd * sd); }

// Two classes (joy, surprise), two FAPs, one cell each, given by mean and sd.
Model TwoClassModel() {
  Model m(std::vector<int>{12, 31});
  const CellKey joy{Emotion::kJoy, CellGender::kMixt, Intensity::kStrong};
  const CellKey surprise{Emotion::kSurprise, CellGender::kMixt, Intensity::kStrong};
  m.SetStats(joy, 0, FapStats::FromMeanSd(0, 350, 120));
  m.SetStats(joy, 1, FapStats::FromMeanSd(0, 10, 40));
  m.SetStats(surprise, 0, FapStats::FromMeanSd(0, -480, 240));
  m.SetStats(surprise, 1, FapStats::FromMeanSd(0, 225, 85));
  return m;
}

TEST(NaiveBayes, PosteriorsOfAHandComputedTwoClassModel) {
  ClassifierOptions o;
  o.var_smoothing = 0;  // the floor is then 1e-12, negligible here
  const GaussianNaiveBayes nb(TwoClassModel(), o);
  const Eigen::Vector2d x(100, 150);
  const double lj = LogNormal(100, 350, 120) + LogNormal(150, 10, 40);
  const double ls = LogNormal(100, -480, 240) + LogNormal(150, 225, 85);
  const double pj = 1 / (1 + std::exp(ls - lj));  // equal priors
  const Prediction p = nb.Classify(x, Gender::kUnknown, Intensity::kStrong);
  EXPECT_NEAR(p.posterior[static_cast<int>(Emotion::kJoy)], pj, 1e-12);
  EXPECT_NEAR(p.posterior[static_cast<int>(Emotion::kSurprise)], 1 - pj, 1e-12);
  EXPECT_NEAR(p.log_posterior[static_cast<int>(Emotion::kJoy)], std::log(pj), 1e-9);
  EXPECT_EQ(p.emotion, pj > 0.5 ? Emotion::kJoy : Emotion::kSurprise);
  EXPECT_EQ(p.posterior[static_cast<int>(Emotion::kAnger)], 0.0);
  EXPECT_EQ(p.intensity, Intensity::kStrong);
}

TEST(NaiveBayes, FiveHundredFeaturesDoNotUnderflow) {
  const int F = 500;
  std::vector<int> ids(F);
  std::iota(ids.begin(), ids.end(), 1000);  // feature ids need not be FAP numbers
  Model m(ids);
  std::mt19937_64 rng(1);
  std::normal_distribution<double> d(0, 1);
  for (int f = 0; f < F; ++f) {
    m.SetStats({Emotion::kAnger, CellGender::kMixt, Intensity::kStrong}, f, FapStats::FromMeanSd(0, 0.0, 1.0));
    m.SetStats({Emotion::kFear, CellGender::kMixt, Intensity::kStrong}, f, FapStats::FromMeanSd(0, 0.1, 1.0));
  }
  Eigen::VectorXd x(F);
  for (int f = 0; f < F; ++f) x[f] = 30.0 + d(rng);  // far from both: every density is tiny
  double product_a = 1, product_f = 1;
  for (int f = 0; f < F; ++f) {
    product_a *= std::exp(LogNormal(x[f], 0.0, 1.0));
    product_f *= std::exp(LogNormal(x[f], 0.1, 1.0));
  }
  ASSERT_EQ(product_a, 0.0);  // the naive product underflows
  ASSERT_EQ(product_f, 0.0);
  ClassifierOptions o;
  o.var_smoothing = 0;
  const Prediction p = GaussianNaiveBayes(m, o).Classify(x, Gender::kUnknown, Intensity::kUnknown);
  // log p(fear)/p(anger) = sum (x - 0)^2/2 - (x - 0.1)^2/2 = sum (0.1 x - 0.005)
  const double log_ratio = (0.1 * x.array() - 0.005).sum();
  EXPECT_EQ(p.emotion, Emotion::kFear);
  EXPECT_NEAR(p.log_posterior[static_cast<int>(Emotion::kAnger)], -log_ratio - std::log1p(std::exp(-log_ratio)), 1e-9 * log_ratio);
  EXPECT_NEAR(p.posterior[static_cast<int>(Emotion::kFear)] + p.posterior[static_cast<int>(Emotion::kAnger)], 1.0, 1e-12);
}

TEST(NaiveBayes, AFapOnlyOneClassHasNeitherFavoursNorPenalisesTheOthers) {
  // Joy lacks FAP 31 (a "*" of Table 2): whatever x_31 is, the posterior is
  // the one FAP 12 alone gives.
  Model m = TwoClassModel();
  m.MutableCell({Emotion::kJoy, CellGender::kMixt, Intensity::kStrong})[1].reset();
  Model only12(std::vector<int>{12, 31});
  for (Emotion e : {Emotion::kJoy, Emotion::kSurprise}) {
    only12.SetStats({e, CellGender::kMixt, Intensity::kStrong}, 0, *(*m.FindCell({e, CellGender::kMixt, Intensity::kStrong}))[0]);
  }
  const GaussianNaiveBayes with(m, {}), without(only12, {});
  for (double x31 : {-500.0, 0.0, 225.0, 900.0}) {
    const Eigen::Vector2d x(-100, x31);
    EXPECT_NEAR(with.Classify(x, Gender::kUnknown, Intensity::kStrong).posterior[static_cast<int>(Emotion::kJoy)],
                without.Classify(x, Gender::kUnknown, Intensity::kStrong).posterior[static_cast<int>(Emotion::kJoy)], 1e-12)
        << "x31 = " << x31;
  }
  // An unavailable value (NaN) is left out the same way.
  const Eigen::Vector2d partial(-100, NAN);
  EXPECT_NEAR(with.Classify(partial, Gender::kUnknown, Intensity::kStrong).posterior[static_cast<int>(Emotion::kJoy)],
              without.Classify(Eigen::Vector2d(-100, 0), Gender::kUnknown, Intensity::kStrong).posterior[static_cast<int>(Emotion::kJoy)], 1e-12);
}

TEST(NaiveBayes, BackgroundDensityIsTheMixtureOfTheClassesThatHaveTheFap) {
  Model m(std::vector<int>{31});
  m.SetStats({Emotion::kJoy, CellGender::kMixt, Intensity::kStrong}, 0, FapStats::FromMeanSd(0, 0, 3));
  m.SetStats({Emotion::kFear, CellGender::kMixt, Intensity::kStrong}, 0, FapStats::FromMeanSd(0, 10, 4));
  m.MutableCell({Emotion::kSadness, CellGender::kMixt, Intensity::kStrong});  // a class without FAP 31
  const GaussianNaiveBayes nb(m, {});
  const auto g = nb.ClassGaussians(Emotion::kSadness, Gender::kUnknown, Intensity::kStrong);
  EXPECT_NEAR(g.mean[0], 5.0, 1e-12);
  EXPECT_NEAR(g.variance[0], (9 + 16) / 2.0 + 25.0, 1e-6);  // mean of variances + variance of means
}

TEST(NaiveBayes, GenderCellsWhereTheModelHasThemElseMixt) {
  const Model m = ReadModel(std::string(FAPBAYES_SOURCE_DIR) + "/models/paper-table2.json");
  const GaussianNaiveBayes nb(m, {});
  const int col12 = m.Column(12);
  EXPECT_EQ(nb.ClassGaussians(Emotion::kJoy, Gender::kFemale, Intensity::kStrong).mean[col12], 351);
  EXPECT_EQ(nb.ClassGaussians(Emotion::kJoy, Gender::kMale, Intensity::kStrong).mean[col12], 365);
  EXPECT_EQ(nb.ClassGaussians(Emotion::kJoy, Gender::kUnknown, Intensity::kStrong).mean[col12], 356);
  EXPECT_EQ(nb.ClassGaussians(Emotion::kSurprise, Gender::kMale, Intensity::kMild).mean[col12], -137);
  const Model ck = ReadModel(std::string(FAPBAYES_SOURCE_DIR) + "/models/ckplus-strong.json");
  const GaussianNaiveBayes ck_nb(ck, {});
  // CK+ has only mixt cells: a female sample uses them.
  EXPECT_EQ(ck_nb.ClassGaussians(Emotion::kJoy, Gender::kFemale, Intensity::kStrong).mean, ck_nb.ClassGaussians(Emotion::kJoy, Gender::kUnknown, Intensity::kStrong).mean);
  // It has no mild cells: asking for mild is an error naming the model.
  Eigen::VectorXd x = Eigen::VectorXd::Zero(33);
  ExpectInputError([&] { ck_nb.Classify(x, Gender::kUnknown, Intensity::kMild); }, {"model:", "no mild cells"});
}

TEST(NaiveBayes, UnknownIntensityIsAMixtureAndNamesTheMostProbableIntensity) {
  const Model m = ReadModel(std::string(FAPBAYES_SOURCE_DIR) + "/models/paper-table2.json");
  const GaussianNaiveBayes nb(m, {});
  Eigen::VectorXd mild = Eigen::VectorXd::Zero(33), strong = Eigen::VectorXd::Zero(33);
  for (int f : {12, 13}) {
    mild[m.Column(f)] = 176;
    strong[m.Column(f)] = 356;
  }
  for (int f : {59, 60}) {
    mild[m.Column(f)] = 232;
    strong[m.Column(f)] = 412;
  }
  mild[m.Column(6)] = mild[m.Column(53)] = 61;
  strong[m.Column(6)] = strong[m.Column(53)] = 133;
  const Prediction pm = nb.Classify(mild, Gender::kUnknown, Intensity::kUnknown);
  const Prediction ps = nb.Classify(strong, Gender::kUnknown, Intensity::kUnknown);
  EXPECT_EQ(pm.emotion, Emotion::kJoy);
  EXPECT_EQ(pm.intensity, Intensity::kMild);
  EXPECT_EQ(ps.emotion, Emotion::kJoy);
  EXPECT_EQ(ps.intensity, Intensity::kStrong);
  // Equal weights (no counts): p(x|joy) = (p_mild + p_strong) / 2.
  const Prediction given_mild = nb.Classify(mild, Gender::kUnknown, Intensity::kMild);
  const Prediction given_strong = nb.Classify(mild, Gender::kUnknown, Intensity::kStrong);
  EXPECT_GT(given_mild.posterior[static_cast<int>(Emotion::kJoy)], 0.5);
  EXPECT_EQ(given_strong.intensity, Intensity::kStrong);
}

TEST(NaiveBayes, TrainedPriorsUseTheTrainingCounts) {
  Trainer t({31});
  for (int k = 0; k < 30; ++k) t.Add(Emotion::kJoy, Gender::kUnknown, Intensity::kStrong, Eigen::VectorXd::Constant(1, k % 5));
  for (int k = 0; k < 10; ++k) t.Add(Emotion::kFear, Gender::kUnknown, Intensity::kStrong, Eigen::VectorXd::Constant(1, k % 5));
  const Model m = t.Finish({});
  ClassifierOptions o;
  o.trained_priors = true;
  o.variance = VarianceEstimate::kMaximumLikelihood;  // m2 / n: the same for both classes here
  const Prediction p = GaussianNaiveBayes(m, o).Classify(Eigen::VectorXd::Constant(1, 2.0), Gender::kUnknown, Intensity::kStrong);
  EXPECT_NEAR(p.posterior[static_cast<int>(Emotion::kJoy)], 0.75, 1e-9);  // same densities: the priors decide
  ExpectInputError([] { ClassifierOptions t; t.trained_priors = true; GaussianNaiveBayes(TwoClassModel(), t, "two.json"); }, {"two.json", "no training counts"});
}

TEST(NaiveBayes, SaveLoadGivesIdenticalPredictions) {
  test::TempDir dir;
  std::mt19937_64 rng(9);
  std::normal_distribution<double> d(0, 50);
  Trainer t(Table1Faps());
  std::vector<Eigen::VectorXd> xs;
  for (int s = 0; s < 600; ++s) {
    Eigen::VectorXd x(33);
    for (int f = 0; f < 33; ++f) x[f] = d(rng) + 30.0 * (s % 6) * ((f + s % 6) % 4 == 0);
    t.Add(static_cast<Emotion>(s % 6), s % 2 ? Gender::kFemale : Gender::kMale, Intensity::kStrong, x);
    xs.push_back(x);
  }
  const Model m = t.Finish({});
  WriteModel(m, dir / "m.json");
  const GaussianNaiveBayes a(m, {}), b(ReadModel(dir / "m.json"), {});
  int right = 0;
  for (std::size_t s = 0; s < xs.size(); ++s) {
    const Prediction pa = a.Classify(xs[s], s % 2 ? Gender::kFemale : Gender::kMale, Intensity::kStrong);
    const Prediction pb = b.Classify(xs[s], s % 2 ? Gender::kFemale : Gender::kMale, Intensity::kStrong);
    EXPECT_EQ(pa.emotion, pb.emotion);
    EXPECT_EQ(pa.log_posterior, pb.log_posterior);
    right += pa.emotion == static_cast<Emotion>(s % 6);
  }
  EXPECT_GT(right, 300);  // the classes are separable enough to learn
}

// A model of four emotions only, with mild cells for two of them and a FAP
// that only one class has: the batch kernel's unused class slots, the
// background density and the intensity mixture.
Model PartialModel() {
  Model m(std::vector<int>(Table1Faps().begin(), Table1Faps().begin() + 7));
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-200, 200), sd(20, 90);
  const Emotion emotions[] = {Emotion::kDisgust, Emotion::kJoy, Emotion::kSadness, Emotion::kSurprise};
  for (Emotion e : emotions) {
    for (Intensity i : {Intensity::kMild, Intensity::kStrong}) {
      if (i == Intensity::kMild && (e == Emotion::kJoy || e == Emotion::kSadness)) continue;
      for (int f = 0; f < 7; ++f) {
        if (f == 6 && e != Emotion::kJoy) continue;
        m.SetStats({e, CellGender::kMixt, i}, f, FapStats::FromMeanSd(0, u(rng), sd(rng)));
      }
    }
  }
  return m;
}

TEST(NaiveBayes, BatchClassificationEqualsOneByOne) {
  std::mt19937_64 rng(12);
  std::normal_distribution<double> d(0, 150);
  for (const std::string name : {"ckplus-strong", "paper-table2", "partial"}) {
    const Model m = name == "partial" ? PartialModel() : ReadModel(std::string(FAPBAYES_SOURCE_DIR) + "/models/" + name + ".json");
    const GaussianNaiveBayes nb(m, {});
    // More rows than a tile of the batch kernel holds, and not a multiple of its lanes.
    Eigen::MatrixXd X(2203, m.num_faps());
    for (Eigen::Index r = 0; r < X.rows(); ++r) {
      for (Eigen::Index c = 0; c < X.cols(); ++c) X(r, c) = d(rng);
    }
    // Rows with unavailable values go through Classify: at the start, the
    // middle and among the last rows (the padded tail of the kernel).
    X(7, 3) = NAN;
    X(1500, 0) = NAN;
    X(2201, 2) = NAN;
    X(2202, 1) = NAN;
    X(900, 4) = 1e150;  // squares near the largest double: differences of huge log-likelihoods
    for (Gender g : {Gender::kUnknown, Gender::kFemale}) {
      for (Intensity i : {Intensity::kUnknown, Intensity::kStrong, Intensity::kMild}) {
        if (i == Intensity::kMild && !m.HasIntensity(i)) continue;
        std::vector<Prediction> batch;
        nb.ClassifyBatch(X, g, i, batch);
        ASSERT_EQ(batch.size(), static_cast<std::size_t>(X.rows()));
        const std::vector<Emotion> labels = nb.PredictBatch(X, g, i);
        for (Eigen::Index r = 0; r < X.rows(); ++r) {
          const Prediction one = nb.Classify(X.row(r).transpose(), g, i);
          EXPECT_EQ(batch[static_cast<std::size_t>(r)].emotion, one.emotion) << name << " row " << r;
          EXPECT_EQ(labels[static_cast<std::size_t>(r)], one.emotion) << name << " row " << r;
          EXPECT_EQ(batch[static_cast<std::size_t>(r)].intensity, one.intensity) << name << " row " << r;
          for (int e = 0; e < kNumEmotions; ++e) {
            const double a = batch[static_cast<std::size_t>(r)].log_posterior[static_cast<std::size_t>(e)], b = one.log_posterior[static_cast<std::size_t>(e)];
            if (std::isinf(b)) {
              EXPECT_EQ(a, b);
            } else {
              EXPECT_NEAR(a, b, 1e-6 * std::max(1.0, std::abs(b))) << name << " row " << r << " class " << e;
            }
          }
        }
      }
    }
  }
}

}  // namespace
}  // namespace fapbayes

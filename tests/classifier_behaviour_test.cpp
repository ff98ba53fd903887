// Behaviour of the statistics policy, checked against hand computations:
// the count-weighted intensity mixture, gender grouping in batches,
// per-row failures and the variance floor (the cross-validation leak and
// the CLI summary: cli_behaviour_test.cpp). Builds without OpenCV, dlib, Boost.
#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <sstream>

#include "classify/naive_bayes.hpp"
#include "classify/prediction_io.hpp"
#include "classify/shared_covariance.hpp"
#include "model/model.hpp"
#include "test_util.hpp"

namespace fapbayes {
namespace {

double Normal(double x, double m, double var) { return std::exp(-0.5 * (x - m) * (x - m) / var) / std::sqrt(2 * M_PI * var); }

// One FAP. Anger: mild (mean 0, sd 1, 30 samples) and strong (mean 4, sd 2,
// 10 samples). Joy: strong only (mean 2, sd 1, 20 samples). Counts recorded,
// scatter matrices (1 x 1: m2) in every cell.
Model MixtureModel() {
  Model m(std::vector<int>{12});
  const auto cell = [&](Emotion e, Intensity i, double n, double mean, double sd) {
    const FapStats s = FapStats::FromMeanSd(n, mean, sd);
    m.SetStats({e, CellGender::kMixt, i}, 0, s);
    m.SetScatter({e, CellGender::kMixt, i}, Eigen::MatrixXd::Constant(1, 1, s.m2));
    m.SetCount(e, i, n);
  };
  cell(Emotion::kAnger, Intensity::kMild, 30, 0.0, 1.0);
  cell(Emotion::kAnger, Intensity::kStrong, 10, 4.0, 2.0);
  cell(Emotion::kJoy, Intensity::kStrong, 20, 2.0, 1.0);
  return m;
}

TEST(ClassifierPolicy, UnknownIntensityIsTheCountWeightedMixtureDiagonal) {
  ClassifierOptions o;
  o.var_smoothing = 0;
  const GaussianNaiveBayes nb(MixtureModel(), o);
  for (double x : {-1.0, 0.5, 1.7, 3.0, 6.0}) {
    // p(x | anger) = 30/40 N(x; 0, 1) + 10/40 N(x; 4, 4); p(x | joy) = N(x; 2, 1); equal priors.
    const double anger = 0.75 * Normal(x, 0, 1) + 0.25 * Normal(x, 4, 4), joy = Normal(x, 2, 1);
    const Prediction p = nb.Classify(Eigen::VectorXd::Constant(1, x), Gender::kUnknown, Intensity::kUnknown);
    EXPECT_NEAR(p.posterior[static_cast<int>(Emotion::kAnger)], anger / (anger + joy), 1e-12) << x;
    EXPECT_NEAR(p.log_posterior[static_cast<int>(Emotion::kJoy)], std::log(joy / (anger + joy)), 1e-9) << x;
    // The predicted intensity is the likelier component of the predicted class.
    if (p.emotion == Emotion::kAnger) {
      EXPECT_EQ(p.intensity, 0.75 * Normal(x, 0, 1) > 0.25 * Normal(x, 4, 4) ? Intensity::kMild : Intensity::kStrong) << x;
    }
  }
  // A given intensity leaves out the other component, and the classes without it.
  const Prediction mild = nb.Classify(Eigen::VectorXd::Constant(1, 1.0), Gender::kUnknown, Intensity::kMild);
  EXPECT_EQ(mild.posterior[static_cast<int>(Emotion::kAnger)], 1.0);
  EXPECT_EQ(mild.posterior[static_cast<int>(Emotion::kJoy)], 0.0);
}

// A model of strong cells and a neutral cell (intensity none, which serves
// mild too): with intensity unknown only strong can be scored, so every
// class's mixture is its strong Gaussian alone, weight 1, the neutral
// class's too: p(x | joy) = N(x; 2, 1), p(x | neutral) = N(x; 0, 4).
TEST(ClassifierPolicy, UnknownIntensityInAModelOfOneIntensityWeighsItOne) {
  Model m(std::vector<int>{12});
  m.SetStats({Emotion::kJoy, CellGender::kMixt, Intensity::kStrong}, 0, FapStats::FromMeanSd(20, 2.0, 1.0));
  m.SetStats({Emotion::kNeutral, CellGender::kMixt, Intensity::kNone}, 0, FapStats::FromMeanSd(20, 0.0, 2.0));
  ClassifierOptions o;
  o.var_smoothing = 0;
  const GaussianNaiveBayes nb(m, o);
  for (double x : {-2.0, 0.7, 1.5, 4.0}) {
    const double joy = Normal(x, 2, 1), neutral = Normal(x, 0, 4);
    const Eigen::MatrixXd X = Eigen::MatrixXd::Constant(1, 1, x);
    std::vector<Prediction> batch;
    nb.ClassifyBatch(X, Gender::kUnknown, Intensity::kUnknown, batch);
    const Prediction one = nb.Classify(X.row(0).transpose(), Gender::kUnknown, Intensity::kUnknown);
    for (const Prediction& p : {batch[0], one}) {
      EXPECT_NEAR(p.posterior[static_cast<int>(Emotion::kJoy)], joy / (joy + neutral), 1e-12) << x;
      EXPECT_EQ(p.intensity, p.emotion == Emotion::kNeutral ? Intensity::kNone : Intensity::kStrong) << x;
    }
  }
}

TEST(ClassifierPolicy, UnknownIntensityIsTheCountWeightedMixtureShared) {
  ClassifierOptions o;
  o.var_smoothing = 0;
  const SharedCovarianceBayes shared(MixtureModel(), o);
  // One FAP: R = 1, so OAS leaves it as it is. Mild pools anger's mild cell
  // alone: 29 * 1 / 29 = 1. Strong pools anger and joy: (9 * 4 + 19 * 1) / (30 - 2) = 55/28.
  const double strong = 55.0 / 28.0;
  EXPECT_NEAR(shared.SharedCovarianceOf(Intensity::kStrong)(0, 0), strong, 2e-12);  // + the 1e-12 minimum floor
  EXPECT_NEAR(shared.SharedCovarianceOf(Intensity::kMild)(0, 0), 1.0, 2e-12);
  for (double x : {-1.0, 0.5, 1.7, 3.0, 6.0}) {
    const double anger = 0.75 * Normal(x, 0, 1) + 0.25 * Normal(x, 4, strong), joy = Normal(x, 2, strong);
    const Prediction p = shared.Classify(Eigen::VectorXd::Constant(1, x), Gender::kUnknown, Intensity::kUnknown);
    EXPECT_NEAR(p.posterior[static_cast<int>(Emotion::kAnger)], anger / (anger + joy), 1e-12) << x;
  }
}

// The shared covariance gets the policy's floor on its diagonal: epsilon =
// var_smoothing * the largest variance of the pooled data of the cells in
// use (one FAP: R = 1, OAS changes nothing). Strong: anger (10, mean 4, sd 2)
// and joy (20, mean 2, sd 1) pooled as data: m2 = 9 * 4 + 19 * 1 + (10 * 20 / 30) * 2^2,
// over 30 samples; mild: anger's 30 samples of sd 1: 29 / 30.
TEST(ClassifierPolicy, TheSharedCovarianceHasTheVarianceFloorOnItsDiagonal) {
  ClassifierOptions o;
  o.var_smoothing = 1e-3;
  const SharedCovarianceBayes shared(MixtureModel(), o);
  const double strong_floor = 1e-3 * (36.0 + 19.0 + 200.0 / 30.0 * 4.0) / 30.0, mild_floor = 1e-3 * 29.0 / 30.0;
  EXPECT_NEAR(shared.SharedCovarianceOf(Intensity::kStrong)(0, 0), 55.0 / 28.0 + strong_floor, 1e-12);
  EXPECT_NEAR(shared.SharedCovarianceOf(Intensity::kMild)(0, 0), 1.0 + mild_floor, 1e-12);
}

// Two FAPs with a NaN for the second: the exact marginal of the first, whose
// variance differs between the intensities (so its log-determinant matters
// in the mixture): the same hand formula as with one FAP.
TEST(ClassifierPolicy, AnUnavailableFapIsMarginalisedInTheSharedMixture) {
  Model m(std::vector<int>{12, 31});
  const auto cell = [&](Emotion e, Intensity i, double n, double mean, double sd) {
    const CellKey key{e, CellGender::kMixt, i};
    const FapStats a = FapStats::FromMeanSd(n, mean, sd), b = FapStats::FromMeanSd(n, -mean, 3.0);
    m.SetStats(key, 0, a);
    m.SetStats(key, 1, b);
    Eigen::Matrix2d scatter;
    scatter << a.m2, 0.5 * std::sqrt(a.m2 * b.m2), 0.5 * std::sqrt(a.m2 * b.m2), b.m2;  // correlation 0.5 within the cell
    m.SetScatter(key, scatter);
    m.SetCount(e, i, n);
  };
  cell(Emotion::kAnger, Intensity::kMild, 30, 0.0, 1.0);
  cell(Emotion::kAnger, Intensity::kStrong, 10, 4.0, 2.0);
  cell(Emotion::kJoy, Intensity::kStrong, 20, 2.0, 1.0);
  ClassifierOptions o;
  o.var_smoothing = 0;
  const SharedCovarianceBayes shared(m, o);
  const double strong = 55.0 / 28.0;  // the pooled variance of FAP 12, as above; shrinkage leaves variances alone
  for (double x : {-1.0, 0.5, 1.7, 3.0, 6.0}) {
    const double anger = 0.75 * Normal(x, 0, 1) + 0.25 * Normal(x, 4, strong), joy = Normal(x, 2, strong);
    const Prediction p = shared.Classify(Eigen::Vector2d(x, NAN), Gender::kUnknown, Intensity::kUnknown);
    EXPECT_NEAR(p.posterior[static_cast<int>(Emotion::kAnger)], anger / (anger + joy), 1e-9) << x;
  }
}

// Many rows at once (formatted on two threads, written in order) are the
// rows one by one: 1,000 of them, ids that need quoting, rows without a true
// emotion, both references; CSV and JSON Lines. One row typed by hand.
TEST(PredictionRows, ManyAtOnceAreTheRowsOneByOne) {
  std::vector<Prediction> predictions(1000);
  std::vector<std::string> ids(1000);
  std::vector<PredictionWriter::Row> rows;
  for (std::size_t n = 0; n < predictions.size(); ++n) {
    Prediction& p = predictions[n];
    p.emotion = static_cast<Emotion>(n % 6);
    p.intensity = n % 3 ? Intensity::kStrong : Intensity::kMild;
    double sum = 0;
    for (std::size_t e = 0; e < 6; ++e) sum += p.posterior[e] = 1.0 / static_cast<double>(1 + (n * 7 + e * 3) % 11);
    for (std::size_t e = 0; e < 6; ++e) p.posterior[e] /= sum;
    ids[n] = n % 10 == 3 ? "s\"" + std::to_string(n) + ",x" : "sample" + std::to_string(n);
    rows.push_back({ids[n], n % 4 ? std::optional<Emotion>(static_cast<Emotion>((n + 1) % 6)) : std::nullopt,
                    n % 5 ? Reference::kOwnNeutral : Reference::kMeanNeutral, &p});
  }
  predictions[0].posterior = {0.5, 0.25, 0.125, 0.0625, 0.0625, 1e-7, 0};
  for (PredictionFormat f : {PredictionFormat::kCsv, PredictionFormat::kJsonl}) {
    std::ostringstream many, one;
    PredictionWriter a(many, f, false), b(one, f, false);
    a.WriteRows(rows, 2);
    for (const auto& r : rows) b.Write(std::string(r.id), r.truth, r.reference, *r.prediction);
    a.Close();
    b.Close();
    EXPECT_EQ(many.str(), one.str());
    const std::string text = many.str();
    EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), f == PredictionFormat::kCsv ? 1001 : 1000);
    if (f == PredictionFormat::kCsv) {
      EXPECT_NE(text.find("\nsample0,,anger,mild,mean-neutral,0.5,0.25,0.125,0.0625,0.0625,1e-07\n"), std::string::npos) << text.substr(0, 300);
      EXPECT_NE(text.find("\n\"s\"\"3,x\",sadness,joy,mild,own-neutral,"), std::string::npos);
    } else {
      EXPECT_EQ(text.substr(0, text.find('\n')),
                "{\"id\":\"sample0\",\"true\":null,\"predicted\":\"anger\",\"intensity\":\"mild\",\"reference\":\"mean-neutral\",\"posterior\":{\"anger\":0.5,"
                "\"disgust\":0.25,\"fear\":0.125,\"joy\":0.0625,\"sadness\":0.0625,\"surprise\":1e-07}}");
    }
  }
}

TEST(ClassifierPolicy, BatchesGroupRowsByGenderAndIntensity) {
  // Female and male joy cells far apart, one mixt cell in between; anger the same for everyone.
  Model m(std::vector<int>{12});
  m.SetStats({Emotion::kJoy, CellGender::kFemale, Intensity::kStrong}, 0, FapStats::FromMeanSd(0, 10, 1));
  m.SetStats({Emotion::kJoy, CellGender::kMale, Intensity::kStrong}, 0, FapStats::FromMeanSd(0, -10, 1));
  m.SetStats({Emotion::kJoy, CellGender::kMixt, Intensity::kStrong}, 0, FapStats::FromMeanSd(0, 0, 10));
  m.SetStats({Emotion::kAnger, CellGender::kMixt, Intensity::kStrong}, 0, FapStats::FromMeanSd(0, 3, 2));
  m.SetStats({Emotion::kAnger, CellGender::kMixt, Intensity::kMild}, 0, FapStats::FromMeanSd(0, 3, 2));
  const GaussianNaiveBayes nb(m, {});
  // x = 10 is joy for a woman, anger for a man (joy's male cell is at -10).
  const Eigen::VectorXd ten = Eigen::VectorXd::Constant(1, 10.0);
  EXPECT_EQ(nb.Classify(ten, Gender::kFemale, Intensity::kStrong).emotion, Emotion::kJoy);
  EXPECT_EQ(nb.Classify(ten, Gender::kMale, Intensity::kStrong).emotion, Emotion::kAnger);
  std::vector<ClassifierInput> samples;
  const std::vector<Gender> genders = {Gender::kFemale, Gender::kMale, Gender::kUnknown, Gender::kMale, Gender::kFemale};
  const std::vector<Intensity> intensities = {Intensity::kStrong, Intensity::kStrong, Intensity::kStrong, Intensity::kMild, Intensity::kMild};
  for (std::size_t k = 0; k < genders.size(); ++k) samples.push_back({&ten, genders[k], intensities[k]});
  const RowPredictions r = ClassifyMany(nb, samples);
  for (std::size_t k = 0; k < samples.size(); ++k) {
    ASSERT_TRUE(r.ok(k)) << k;
    const Prediction one = nb.Classify(ten, genders[k], intensities[k]);
    EXPECT_EQ(r.prediction(k).emotion, one.emotion) << k;
    for (std::size_t e = 0; e < kNumEmotions; ++e) EXPECT_NEAR(r.prediction(k).posterior[e], one.posterior[e], 1e-12) << k;
  }
  EXPECT_EQ(r.prediction(0).emotion, Emotion::kJoy);
  EXPECT_EQ(r.prediction(1).emotion, Emotion::kAnger);
}

TEST(ClassifierPolicy, RowsTheModelCannotClassifyFailOneByOneAndSayWhy) {
  Model m(std::vector<int>{12});
  m.SetStats({Emotion::kJoy, CellGender::kMixt, Intensity::kStrong}, 0, FapStats::FromMeanSd(0, 10, 1));
  m.SetStats({Emotion::kAnger, CellGender::kMixt, Intensity::kStrong}, 0, FapStats::FromMeanSd(0, -10, 1));
  const GaussianNaiveBayes nb(m, {}, "strong.json");
  const Eigen::VectorXd x = Eigen::VectorXd::Constant(1, 9.0);
  const RowPredictions r = ClassifyMany(nb, {{&x, Gender::kUnknown, Intensity::kStrong}, {&x, Gender::kUnknown, Intensity::kMild},
                                             {&x, Gender::kFemale, Intensity::kUnknown}});
  EXPECT_TRUE(r.ok(0));
  EXPECT_FALSE(r.ok(1));
  EXPECT_TRUE(r.ok(2));
  EXPECT_EQ(r.failed(), 1u);
  EXPECT_NE(r.error(1).find("strong.json: the model has no mild cells"), std::string::npos) << r.error(1);
  EXPECT_THROW(r.prediction(1), std::logic_error);  // a failed row has no emotion to read
  EXPECT_EQ(r.prediction(0).emotion, Emotion::kJoy);
}

TEST(ClassifierPolicy, TheVarianceFloorIsVarSmoothingTimesTheLargestPooledVariance) {
  // FAP 31 does not vary within either class (sd 0 from 5 samples each).
  // Pooled data of the cells in use, per FAP: f12: two cells of 5 samples,
  // means 0 and 10, m2 4 * 4 each: total m2 = 16 + 16 + (5 * 5 / 10) * 100 = 282,
  // variance 282 / 10 = 28.2; f31: means 1 and 3, m2 0: 0 + 0 + 2.5 * 4 = 10, variance 1.
  Model m(std::vector<int>{12, 31});
  m.SetStats({Emotion::kJoy, CellGender::kMixt, Intensity::kStrong}, 0, FapStats::FromMeanSd(5, 0, 2));
  m.SetStats({Emotion::kJoy, CellGender::kMixt, Intensity::kStrong}, 1, FapStats::FromMeanSd(5, 1, 0));
  m.SetStats({Emotion::kFear, CellGender::kMixt, Intensity::kStrong}, 0, FapStats::FromMeanSd(5, 10, 2));
  m.SetStats({Emotion::kFear, CellGender::kMixt, Intensity::kStrong}, 1, FapStats::FromMeanSd(5, 3, 0));
  ClassifierOptions o;
  o.var_smoothing = 1e-3;
  const GaussianNaiveBayes nb(m, o);
  const auto g = nb.ClassGaussians(Emotion::kJoy, Gender::kUnknown, Intensity::kStrong);
  EXPECT_NEAR(g.variance[1], 1e-3 * 28.2, 1e-12);       // 0 + the floor
  EXPECT_NEAR(g.variance[0], 4.0 + 1e-3 * 28.2, 1e-12);  // sd^2 + the floor
  // A sample off both constant values still gets finite, normalised posteriors.
  const Prediction p = nb.Classify(Eigen::Vector2d(5, 2.5), Gender::kUnknown, Intensity::kStrong);
  EXPECT_TRUE(std::isfinite(p.log_posterior[static_cast<int>(Emotion::kJoy)]));
  EXPECT_NEAR(p.posterior[static_cast<int>(Emotion::kJoy)] + p.posterior[static_cast<int>(Emotion::kFear)], 1.0, 1e-12);
  EXPECT_EQ(p.emotion, Emotion::kFear);  // 2.5 is 0.5 from fear's 3, 1.5 from joy's 1: the floor's scale decides
  // Without the var-smoothing part, the floor is 1e-12 FAPU^2.
  o.var_smoothing = 0;
  EXPECT_NEAR(GaussianNaiveBayes(m, o).ClassGaussians(Emotion::kJoy, Gender::kUnknown, Intensity::kStrong).variance[1], 1e-12, 1e-24);
}

}  // namespace
}  // namespace fapbayes

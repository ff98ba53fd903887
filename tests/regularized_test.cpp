// Regularised discriminant analysis (classify/regularized.hpp): each
// class's covariance blended with the shared one, the densities against a
// Gaussian written out here for two FAPs, the marginal of an unavailable
// FAP, the batch path, and alpha = 1 as the shared model itself.
#include <gtest/gtest.h>

#include <cmath>

#include "classify/classifier.hpp"
#include "classify/regularized.hpp"
#include "classify/shared_covariance.hpp"

namespace fapbayes {
namespace {

// Two FAPs, joy and sadness at strong (mixt cells), 6 samples each, with
// scatter matrices typed here: joy's FAPs move together, sadness's apart.
Model TwoClassModel() {
  Model m(std::vector<int>{3, 31});
  const CellKey joy{Emotion::kJoy, CellGender::kMixt, Intensity::kStrong}, sad{Emotion::kSadness, CellGender::kMixt, Intensity::kStrong};
  Eigen::MatrixXd s_joy(2, 2), s_sad(2, 2);
  s_joy << 5.0, 4.0, 4.0, 5.0;    // / 5: variances 1, covariance 0.8
  s_sad << 10.0, -2.0, -2.0, 5.0;  // / 5: variances 2 and 1, covariance -0.4
  const auto stats = [](double mean, double m2) { return FapStats{6, mean, m2, std::sqrt(m2 / 5)}; };
  m.SetStats(joy, 0, stats(1.0, 5.0));
  m.SetStats(joy, 1, stats(2.0, 5.0));
  m.SetStats(sad, 0, stats(-1.0, 10.0));
  m.SetStats(sad, 1, stats(0.5, 5.0));
  m.SetScatter(joy, s_joy);
  m.SetScatter(sad, s_sad);
  return m;
}

// log N(x; m, S) for 2 x 2 S, written out: -log(2 pi) - log(det) / 2 - d^T S^-1 d / 2.
double LogNormal2(const Eigen::Vector2d& x, const Eigen::Vector2d& m, const Eigen::Matrix2d& s) {
  const double det = s(0, 0) * s(1, 1) - s(0, 1) * s(1, 0);
  const Eigen::Vector2d d = x - m;
  const double q = (s(1, 1) * d[0] * d[0] - 2 * s(0, 1) * d[0] * d[1] + s(0, 0) * d[1] * d[1]) / det;
  return -std::log(2 * M_PI) - 0.5 * std::log(det) - 0.5 * q;
}

// The two observation models of TwoClassModel with blend alpha.
struct Both {
  RegularizedGaussians rda;
  SharedGaussians shared;
};
Both Models(double alpha) {
  ClassifierOptions o;
  o.rda_alpha = alpha;
  return {RegularizedGaussians(TwoClassModel(), o), SharedGaussians(TwoClassModel(), o)};
}

TEST(Rda, EachClassHasItsOwnCovarianceBlendedWithTheSharedOne) {
  const Both both = Models(0.25);
  const RegularizedGaussians& rda = both.rda;
  const Eigen::MatrixXd& pooled = both.shared.SharedCovarianceOf(Intensity::kStrong);
  Eigen::Matrix2d joy_own, sad_own;
  joy_own << 1.0, 0.8, 0.8, 1.0;
  sad_own << 2.0, -0.4, -0.4, 1.0;
  const Eigen::Matrix2d joy = 0.75 * joy_own + 0.25 * pooled, sad = 0.75 * sad_own + 0.25 * pooled;
  // Classes in model.Emotions() order: joy, sadness.
  EXPECT_LT((rda.ClassCovariance(CellGender::kMixt, Intensity::kStrong, 0) - joy).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((rda.ClassCovariance(CellGender::kMixt, Intensity::kStrong, 1) - sad).cwiseAbs().maxCoeff(), 1e-12);
  const Eigen::Vector2d x(0.3, 1.1);
  const Eigen::VectorXd ll = rda.LogLikelihoods(CellGender::kMixt, Intensity::kStrong, x);
  EXPECT_NEAR(ll[0], LogNormal2(x, {1.0, 2.0}, joy), 1e-10);
  EXPECT_NEAR(ll[1], LogNormal2(x, {-1.0, 0.5}, sad), 1e-10);
  // FAP 31 unavailable: the marginal of FAP 3, a normal of variance Sigma(0, 0).
  const Eigen::Vector2d half(0.3, std::nan(""));
  const Eigen::VectorXd lm = rda.LogLikelihoods(CellGender::kMixt, Intensity::kStrong, half);
  EXPECT_NEAR(lm[0], -0.5 * std::log(2 * M_PI * joy(0, 0)) - 0.5 * (0.3 - 1.0) * (0.3 - 1.0) / joy(0, 0), 1e-10);
  EXPECT_NEAR(lm[1], -0.5 * std::log(2 * M_PI * sad(0, 0)) - 0.5 * (0.3 + 1.0) * (0.3 + 1.0) / sad(0, 0), 1e-10);
  // The batch path: the same, plus the offset of each class.
  Eigen::MatrixXd X(3, 2);
  X << 0.3, 1.1, -2.0, 0.0, 1.5, 2.5;
  const double offset[2] = {-0.7, -0.2};
  double out[2 * 3];
  rda.ScoreBlock(X, 0, 3, CellGender::kMixt, Intensity::kStrong, false, offset, out, 3);
  for (Eigen::Index r = 0; r < 3; ++r) {
    const Eigen::VectorXd one = rda.LogLikelihoods(CellGender::kMixt, Intensity::kStrong, X.row(r).transpose());
    EXPECT_NEAR(out[r], one[0] - 0.7, 1e-10) << r;
    EXPECT_NEAR(out[3 + r], one[1] - 0.2, 1e-10) << r;
  }
  // An intensity it has no tables of is a programming error, not a crash.
  EXPECT_THROW(rda.LogLikelihoods(CellGender::kMixt, Intensity::kMild, x), std::invalid_argument);
}

TEST(Rda, AlphaOneIsTheSharedModelAndAlphaOutsideItsRangeIsRefused) {
  const Both both = Models(1.0);
  const RegularizedGaussians& rda = both.rda;
  const SharedGaussians& shared = both.shared;
  const Model m = TwoClassModel();
  ClassifierOptions o;
  for (const Eigen::Vector2d& x : {Eigen::Vector2d(0.3, 1.1), Eigen::Vector2d(-3, 4), Eigen::Vector2d(1, std::nan(""))}) {
    const Eigen::VectorXd a = rda.LogLikelihoods(CellGender::kMixt, Intensity::kStrong, x), b = shared.LogLikelihoods(CellGender::kMixt, Intensity::kStrong, x);
    EXPECT_LT((a - b).cwiseAbs().maxCoeff(), 1e-10) << x.transpose();
  }
  for (double bad : {0.0, -0.1, 1.5, std::nan("")}) {
    o.rda_alpha = bad;
    EXPECT_THROW(RegularizedGaussians(m, o), std::invalid_argument) << bad;
  }
  // Through the classifier: covariance rda, its name, and posteriors that sum to 1.
  o.rda_alpha = 0.5;
  o.covariance = Covariance::kRda;
  const auto c = MakeClassifier(m, o, "m");
  EXPECT_EQ(c->covariance(), Covariance::kRda);
  EXPECT_EQ(Name(Covariance::kRda), "rda");
  EXPECT_EQ(ParseCovariance("RDA"), Covariance::kRda);
  const Prediction p = c->Classify(Eigen::Vector2d(0.9, 2.1), Gender::kUnknown, Intensity::kStrong);
  EXPECT_EQ(p.emotion, Emotion::kJoy);
  EXPECT_NEAR(p.posterior[static_cast<std::size_t>(Emotion::kJoy)] + p.posterior[static_cast<std::size_t>(Emotion::kSadness)], 1.0, 1e-12);
}

}  // namespace
}  // namespace fapbayes

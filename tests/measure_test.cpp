#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <Eigen/LU>

#include "core/text.hpp"
#include "landmarks/landmark_io.hpp"
#include "measure/fap_source.hpp"
#include "measure/measure.hpp"
#include "mpeg4/ibug68.hpp"
#include "test_util.hpp"

namespace fapbayes {
namespace {

using test::ExpectInputError;

// The mean face at 1.5x, somewhere in an image. It is level (the eye centres
// have the same y), so the de-roll leaves it as it is and the units can be
// computed here from their definitions, independently of the code.
LandmarkSet Neutral() { return test::MeanNeutralFace(1.5, 321.0, 245.0); }

Eigen::Vector2d Mean(const LandmarkSet& s, std::initializer_list<int> idx) {
  Eigen::Vector2d m = Eigen::Vector2d::Zero();
  for (int i : idx) m += s.points.col(i);
  return m / static_cast<double>(idx.size());
}

// Units by hand (fap-measurement.md section 4), in pixels per FAPU.
double HandUnit(const LandmarkSet& n, FapUnit u) {
  const Eigen::Vector2d le = Mean(n, {42, 43, 44, 45, 46, 47}), re = Mean(n, {36, 37, 38, 39, 40, 41});
  switch (u) {
    case FapUnit::kES: return (le.x() - re.x()) / 1024;
    case FapUnit::kIRISD: return ((Mean(n, {46, 47}).y() - Mean(n, {43, 44}).y()) + (Mean(n, {40, 41}).y() - Mean(n, {37, 38}).y())) / 2 / 1024;
    case FapUnit::kENS: return (n.points(1, 33) - (le.y() + re.y()) / 2) / 1024;
    case FapUnit::kMNS: return (n.points(1, 62) - n.points(1, 33)) / 1024;
    case FapUnit::kMW: return (n.points(0, 54) - n.points(0, 48)) / 1024;
    default: return NAN;
  }
}

FapMeasurement Measure(const LandmarkSet& n, const LandmarkSet& e) { return MeasureFaps(n, e, MeasureOptions{}, "test"); }

// Samples from any source, measured through FapSource::FromSamples: each
// row is MeasureFaps of its own pair, also when the neutral changes from one
// sample to the next and back (the neutral's half is kept only while the
// neutral is the same face), and a sample without a neutral frame is
// measured against the mean face.
TEST(SampleSources, RowsAreEachPairsMeasurementWhateverTheNeutralBefore) {
  class Listed : public SampleSource {
   public:
    explicit Listed(std::vector<Sample> samples) : samples_(std::move(samples)) {}
    BatchSummary ForEach(const BatchOptions& options, const std::function<void(const Sample&)>& fn) override {
      std::size_t k = 0;
      return RunBatch(options, [&] {
        if (k == samples_.size()) return false;
        fn(samples_[k++]);
        return true;
      });
    }

   private:
    std::vector<Sample> samples_;
  };
  const LandmarkSet a = Neutral();
  LandmarkSet b = a;
  b.points(1, 57) += 2.0;  // another neutral: its lower lip 2 pixels lower
  LandmarkSet e = a;
  e.points(1, 57) += 4.0;
  e.points(0, 54) += 3.0;
  const LandmarkSet mean_face = MeanFaceReference().landmarks();
  std::vector<Sample> samples;
  const std::vector<const LandmarkSet*> neutrals = {&a, &a, &b, &a, nullptr, &b};
  for (std::size_t k = 0; k < neutrals.size(); ++k) {
    Sample s;
    s.ref.id = "s" + std::to_string(k);
    if (neutrals[k]) {
      s.ref.neutral = "n.txt";
      s.neutral = *neutrals[k];
    }
    s.expressive = e;
    samples.push_back(s);
  }
  const auto rows = FapSource::FromSamples(std::make_unique<Listed>(samples), MeasureOptions{});
  std::vector<FapRow> got;
  const BatchSummary summary = rows->ForEach(BatchOptions{}, [&](const FapRow& r) { got.push_back(r); });
  ASSERT_EQ(summary.processed, neutrals.size());
  ASSERT_EQ(got.size(), neutrals.size());
  for (std::size_t k = 0; k < neutrals.size(); ++k) {
    const Eigen::VectorXd want = MeasureFaps(neutrals[k] ? *neutrals[k] : mean_face, e, MeasureOptions{}, "want").values;
    EXPECT_TRUE(got[k].values.cwiseEqual(want).all()) << "sample " << k;
    EXPECT_EQ(got[k].reference, neutrals[k] ? Reference::kOwnNeutral : Reference::kMeanNeutral);
    EXPECT_EQ(got[k].id, "s" + std::to_string(k));
  }
  EXPECT_GT((got[2].values - got[1].values).cwiseAbs().maxCoeff(), 1.0) << "the two neutrals measure differently";
}

TEST(Measure, NeutralAgainstItselfGivesZeros) {
  const auto m = Measure(Neutral(), Neutral());
  ASSERT_EQ(m.values.size(), 33);
  EXPECT_LT(m.values.cwiseAbs().maxCoeff(), 1e-9);
}

TEST(Measure, MovingFp41UpByKPixelsGivesFap31EqualsKOverEns) {
  const LandmarkSet n = Neutral();
  LandmarkSet e = n;
  const double k = 3.25;
  e.points(1, 22) -= k;  // iBUG 22 is FP 4.1, the subject's left inner brow; up = -y
  const auto m = Measure(n, e);
  const auto& faps = Table1Faps();
  for (std::size_t i = 0; i < faps.size(); ++i) {
    const double expected = faps[i] == 31 ? k / HandUnit(n, FapUnit::kENS) : 0.0;
    EXPECT_NEAR(m.values[static_cast<Eigen::Index>(i)], expected, 1e-9) << FapColumnName(faps[i]);
  }
  EXPECT_NEAR(m.values[15], 3.25 * 1024 / (1.5 * 72.8813), 1e-6);  // ENS0 of the mean face: y(33) - mean y of points 36..47 = 72.8813 at ES0 = 100
}

// For every one of the 33 FAPs: move the points of its FP by k pixels in the
// FAP's positive direction; that FAP reads k / unit and every FAP on another
// FP or axis stays 0.
TEST(Measure, EachFapOnEachAxisAndUnitReadsItsDisplacement) {
  const LandmarkSet n = Neutral();
  const double k = 2.0;
  for (int number : Table1Faps()) {
    const FapInfo& fap = Fap(number);
    const auto axis = ImageAxisOf(fap);
    ASSERT_TRUE(axis.has_value());
    LandmarkSet e = n;
    for (int p : FindIbugFpSource(fap.fp)->points) e.points(axis->axis, p) += axis->sign * k;
    const auto m = Measure(n, e);
    const auto& faps = Table1Faps();
    for (std::size_t i = 0; i < faps.size(); ++i) {
      const FapInfo& other = Fap(faps[i]);
      const bool same = other.fp == fap.fp && ImageAxisOf(other)->axis == axis->axis;
      const double expected = same ? ImageAxisOf(other)->sign * axis->sign * k / HandUnit(n, other.unit) : 0.0;
      EXPECT_NEAR(m.values[static_cast<Eigen::Index>(i)], expected, 1e-9) << "moving " << FapColumnName(number) << ", reading " << FapColumnName(faps[i]);
    }
    const auto idx = std::find(faps.begin(), faps.end(), number) - faps.begin();
    EXPECT_NEAR(m.values[idx], k / HandUnit(n, fap.unit), 1e-9) << FapColumnName(number);
  }
}

TEST(Measure, SubjectsLeftMouthCornerMovingToImageRightIsPositiveStretch) {
  const LandmarkSet n = Neutral();
  // iBUG 64 (FP 2.4, the subject's left inner lip corner) is on the image's right.
  ASSERT_GT(n.points(0, 64), n.points(0, 60));
  LandmarkSet e = n;
  e.points(0, 64) += 4.0;  // toward the image's right = outward for the subject's left corner
  e.points(0, 60) -= 4.0;  // the subject's right corner outward = toward the image's left
  const auto m = Measure(n, e);
  const auto& faps = Table1Faps();
  const auto at = [&](int f) { return m.values[std::find(faps.begin(), faps.end(), f) - faps.begin()]; };
  EXPECT_GT(at(6), 0.0);   // stretch_l_cornerlip
  EXPECT_GT(at(7), 0.0);   // stretch_r_cornerlip
  EXPECT_NEAR(at(6), at(7), 1e-9);
  // Brows drawn toward the midline: squeeze is positive for both sides.
  LandmarkSet s = n;
  s.points(0, 22) -= 3.0;  // subject's left inner brow toward the image's left (the midline)
  s.points(0, 21) += 3.0;
  const auto q = Measure(n, s);
  EXPECT_GT(q.values[std::find(faps.begin(), faps.end(), 37) - faps.begin()], 0.0);
  EXPECT_GT(q.values[std::find(faps.begin(), faps.end(), 38) - faps.begin()], 0.0);
}

LandmarkSet Transformed(const LandmarkSet& s, double scale, double angle, const Eigen::Vector2d& t) {
  LandmarkSet out = s;
  Eigen::Matrix2d r;
  r << std::cos(angle), -std::sin(angle), std::sin(angle), std::cos(angle);
  out.points = ((scale * r) * s.points).colwise() + t;
  return out;
}

LandmarkSet Expression(const LandmarkSet& n, std::mt19937_64& rng) {
  std::normal_distribution<double> d(0.0, 2.0);  // the test only needs some expression
  LandmarkSet e = n;
  for (int p = 0; p < 68; ++p) {
    if (std::find(IbugStablePoints().begin(), IbugStablePoints().end(), p) != IbugStablePoints().end()) continue;
    e.points(0, p) += d(rng);
    e.points(1, p) += d(rng);
  }
  return e;
}

TEST(Measure, RigidMotionOfTheExpressiveFrameOrOfBothLeavesFapsUnchanged) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> scale(0.5, 2.0), angle(-M_PI / 6, M_PI / 6), shift(-500, 500);
  const LandmarkSet n = Neutral();
  for (int trial = 0; trial < 50; ++trial) {
    const LandmarkSet e = Expression(n, rng);
    const auto reference = Measure(n, e);
    const double s = scale(rng), a = angle(rng);
    const Eigen::Vector2d t(shift(rng), shift(rng));
    const auto moved_expressive = Measure(n, Transformed(e, s, a, t));
    const auto moved_both = Measure(Transformed(n, s, a, t), Transformed(e, s, a, t));
    EXPECT_LT((moved_expressive.values - reference.values).cwiseAbs().maxCoeff(), 1e-6) << "trial " << trial;
    EXPECT_LT((moved_both.values - reference.values).cwiseAbs().maxCoeff(), 1e-6) << "trial " << trial;
    EXPECT_GT(reference.values.cwiseAbs().maxCoeff(), 10.0);  // there was an expression to measure
  }
}

TEST(Measure, DerollMakesRolledNeutralFacesLevel) {
  // A neutral face rolled by 20 degrees and its expression rolled likewise
  // measure as the level pair does.
  std::mt19937_64 rng(3);
  const LandmarkSet n = Neutral();
  const LandmarkSet e = Expression(n, rng);
  const Eigen::Vector2d c = (Mean(n, {42, 43, 44, 45, 46, 47}) + Mean(n, {36, 37, 38, 39, 40, 41})) / 2;
  Eigen::Matrix2d r;
  r << std::cos(0.35), -std::sin(0.35), std::sin(0.35), std::cos(0.35);
  const auto roll = [&](const LandmarkSet& s) { return Transformed(s, 1.0, 0.35, c - r * c); };
  EXPECT_LT((Measure(roll(n), roll(e)).values - Measure(n, e).values).cwiseAbs().maxCoeff(), 1e-9);
  // Without the de-roll ("no-rigid" keeps it, "raw" has none) the rolled pair measures differently.
  const auto raw = MeasureFaps(roll(n), roll(e), MeasureOptionsByName("raw"), "t");
  EXPECT_GT((raw.values - Measure(n, e).values).cwiseAbs().maxCoeff(), 1.0);
}

TEST(Measure, DegenerateNeutralFacesAreErrorsNamingTheUnit) {
  // Close the eyes: put the upper lids on the lower ones.
  LandmarkSet closed = Neutral();
  closed.points.col(37) = closed.points.col(41);
  closed.points.col(38) = closed.points.col(40);
  closed.points.col(43) = closed.points.col(47);
  closed.points.col(44) = closed.points.col(46);
  closed.source = "s.txt";
  ExpectInputError([&] { MeasureFaps(closed, closed, MeasureOptions{}, "S1"); }, {"s.txt: sample S1:", "IRISD0", "degenerate"});
  LandmarkSet mirrored = Neutral();
  mirrored.points.row(0) *= -1.0;  // points in the wrong order: left and right swapped
  mirrored.source = "m.pts";
  ExpectInputError([&] { MeasureFaps(mirrored, mirrored, MeasureOptionsByName("raw"), "m"); }, {"m.pts: sample m:", "ES0"});
  LandmarkSet point = Neutral();
  point.points.setConstant(5.0);
  point.source = "p.txt";
  ExpectInputError([&] { MeasureFaps(point, point, MeasureOptions{}, "p"); }, {"p.txt: sample p:", "coincide"});
}

TEST(Measure, FeaturePointInputMeasuresTheFapsItHasAndMarksTheRestUnavailable) {
  const LandmarkSet n68 = Neutral();
  LandmarkSet e68 = n68;
  e68.points(1, 22) -= 5.0;
  e68.points(1, 66) += 3.0;  // FP 2.3 down: raise_b_midlip negative
  LandmarkSet n = ParseFpFile(FormatFpFile(n68), "n.fp");
  LandmarkSet e = ParseFpFile(FormatFpFile(e68), "e.fp");
  const auto full = Measure(n68, e68);
  const auto from_fps = Measure(n, e);
  // Stable FPs 9.3 and the eye corners are a subset of the 68-point stable
  // points; with no head motion both fits are the identity.
  EXPECT_LT((full.values - from_fps.values).cwiseAbs().maxCoeff(), 1e-9);
  // Drop FP 2.3 from the expressive frame: FAP 5 becomes unavailable, not guessed.
  LandmarkSet e_less;
  e_less.scheme = LandmarkScheme::kMpeg4Fp;
  std::string text;
  const std::string e_text = FormatFpFile(e68);
  for (std::string_view line : SplitLines(e_text)) {
    if (!StartsWith(line, "2.3 ")) text += std::string(line) + "\n";
  }
  const auto partial = Measure(n, ParseFpFile(text, "e2.fp"));
  const auto& faps = Table1Faps();
  for (std::size_t i = 0; i < faps.size(); ++i) {
    if (faps[i] == 5) {
      EXPECT_TRUE(std::isnan(partial.values[static_cast<Eigen::Index>(i)]));
    } else {
      EXPECT_NEAR(partial.values[static_cast<Eigen::Index>(i)], full.values[static_cast<Eigen::Index>(i)], 1e-9);
    }
  }
  // Without the eye centres nothing can be measured.
  ExpectInputError([&] { Measure(ParseFpFile("9.3 1 2\n3.7 5 5\n", "x.fp"), e); }, {"x.fp", "3.5 and 3.6"});
}

TEST(Measure, FitSimilarityRecoversATransformWithoutReflection) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> d(0.0, 30.0);
  Eigen::Matrix2Xd a(2, 8);
  for (int j = 0; j < 8; ++j) a.col(j) = Eigen::Vector2d(d(rng), d(rng));
  const LandmarkSet s{LandmarkScheme::kIbug68, a, {}, "", std::nullopt, ""};
  const LandmarkSet b = Transformed(s, 1.7, -0.4, {10, -20});
  const Similarity t = FitSimilarity(a, b.points);
  EXPECT_NEAR(t.linear.determinant(), 1.7 * 1.7, 1e-9);
  EXPECT_NEAR((t.linear * a + t.translation.replicate(1, 8) - b.points).norm(), 0.0, 1e-9);
  // A mirrored target is fitted by a rotation (positive determinant), not a reflection.
  Eigen::Matrix2Xd m = a;
  m.row(0) *= -1;
  EXPECT_GT(FitSimilarity(a, m).linear.determinant(), 0.0);
}

}  // namespace
}  // namespace fapbayes

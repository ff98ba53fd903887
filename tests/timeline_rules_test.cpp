// The documented rules of the timeline, each with an exact answer, checked
// by small tests of the kind that catch one-line mistakes (issue 29, item
// 8): hand computations (steps of zero and of two seconds), a brute-force
// oracle (fixed lag L at frame t is the smoothing of frames 0..t+L), a
// contract (the neutral class at rest has the mild pool's spread), a
// scenario (no frame is neutral: the most neutral tenth), and a reference
// implementation (the apex rule on random runs).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "model/covariance.hpp"
#include "model/model.hpp"
#include "timeline/hmm.hpp"
#include "timeline/neutral.hpp"
#include "timeline/timeline.hpp"

namespace fapbayes {
namespace {

Eigen::MatrixXd Log2(double a0, double b0, double a1, double b1) {
  Eigen::MatrixXd m(2, 2);
  m << std::log(a0), std::log(b0), std::log(a1), std::log(b1);
  return m;
}

// Two states, emissions (0.8, 0.2) then (0.3, 0.7); the forward filter (lag 0) at frame 1.
TEST(TimelineRules, ATimeStepOfZeroKeepsTheStateAndOneOfTwoSecondsSquaresTheStay) {
  FilterOptions o;
  o.stay = 0.5;
  // dt = 0: one state; frame 1 = (0.8 * 0.3, 0.2 * 0.7) / 0.38.
  const Eigen::MatrixXd same = FixedLagPosteriors(Log2(0.8, 0.2, 0.3, 0.7), {3.0, 3.0}, o, 0);
  EXPECT_NEAR(same(1, 0), 0.24 / 0.38, 1e-12);
  EXPECT_NEAR(same(1, 1), 0.14 / 0.38, 1e-12);
  // dt = 2 s: stay 0.5^2 = 0.25; predicted (0.25 * 0.8 + 0.75 * 0.2, 0.25 * 0.2 + 0.75 * 0.8) = (0.35, 0.65);
  // times (0.3, 0.7): (0.105, 0.455) / 0.56.
  const Eigen::MatrixXd two = FixedLagPosteriors(Log2(0.8, 0.2, 0.3, 0.7), {1.0, 3.0}, o, 0);
  EXPECT_NEAR(two(1, 0), 0.105 / 0.56, 1e-12);
  EXPECT_NEAR(two(1, 1), 0.455 / 0.56, 1e-12);
  // The smoother agrees at the last frame (nothing after it), and at frame 0 with dt = 0 the state is the same:
  // smoothed frame 0 = frame 1's filtered posterior.
  const Eigen::MatrixXd smooth = SmoothPosteriors(Log2(0.8, 0.2, 0.3, 0.7), {3.0, 3.0}, o);
  EXPECT_NEAR(smooth(0, 0), 0.24 / 0.38, 1e-12);
  EXPECT_NEAR(smooth(1, 0), 0.24 / 0.38, 1e-12);
}

TEST(TimelineRules, FixedLagAtFrameTIsTheSmoothingOfFramesUpToTPlusTheLag) {
  std::mt19937 rng(29);
  std::normal_distribution<double> noise(0.0, 2.0);
  const Eigen::Index T = 40, K = 7;
  Eigen::MatrixXd log_emission(T, K);
  for (Eigen::Index t = 0; t < T; ++t) {
    for (Eigen::Index k = 0; k < K; ++k) log_emission(t, k) = noise(rng);
  }
  log_emission.row(7).setConstant(std::nan(""));  // a frame without a face: flat
  std::vector<double> times(T);
  for (Eigen::Index t = 1; t < T; ++t) times[static_cast<std::size_t>(t)] = times[static_cast<std::size_t>(t - 1)] + (t % 9 == 4 ? 0.0 : 0.04 * (1 + t % 3));
  FilterOptions o;
  o.stay = 0.3;
  for (int lag : {1, 3, 10}) {
    const Eigen::MatrixXd fixed = FixedLagPosteriors(log_emission, times, o, lag);
    for (Eigen::Index t = 0; t < T; ++t) {
      const Eigen::Index end = std::min(T - 1, t + lag);
      const std::vector<double> head(times.begin(), times.begin() + end + 1);
      const Eigen::MatrixXd oracle = SmoothPosteriors(log_emission.topRows(end + 1), head, o);
      for (Eigen::Index k = 0; k < K; ++k) ASSERT_NEAR(fixed(t, k), oracle(t, k), 1e-12) << "lag " << lag << " frame " << t << " class " << k;
    }
  }
}

// Mild cells of anger and joy (2 FAPs) with scatter matrices typed here, and a strong pool of another spread.
TEST(TimelineRules, TheNeutralClassAtRestHasMeanZeroAndTheMildPoolsSpread) {
  Model m(std::vector<int>{3, 4});
  const auto cell = [&](Emotion e, Intensity i, double n, double s00, double s11, double s01) {
    Eigen::MatrixXd S(2, 2);
    S << s00, s01, s01, s11;
    for (int f = 0; f < 2; ++f) m.SetStats({e, CellGender::kMixt, i}, f, FapStats{n, 1.0 + f, S(f, f), std::sqrt(S(f, f) / (n - 1))});
    m.SetScatter({e, CellGender::kMixt, i}, S);
    m.SetCount(e, i, n);
  };
  cell(Emotion::kAnger, Intensity::kMild, 5, 8.0, 4.0, 1.0);
  cell(Emotion::kJoy, Intensity::kMild, 7, 10.0, 2.0, -3.0);
  cell(Emotion::kAnger, Intensity::kStrong, 4, 90.0, 60.0, 5.0);
  cell(Emotion::kJoy, Intensity::kStrong, 4, 30.0, 45.0, 2.0);
  const Model rest = WithNeutralAtRest(m, "m.json");
  const Model::Cell* neutral = rest.FindCell({Emotion::kNeutral, CellGender::kMixt, Intensity::kNone});
  ASSERT_NE(neutral, nullptr);
  // The mild pool: (S_anger + S_joy) / (5 + 7 - 2) = (18, 6; -2) / 10.
  EXPECT_DOUBLE_EQ((*neutral)[0]->mean, 0.0);
  EXPECT_DOUBLE_EQ((*neutral)[1]->mean, 0.0);
  EXPECT_NEAR((*neutral)[0]->SampleVariance(), 1.8, 1e-12);
  EXPECT_NEAR((*neutral)[1]->SampleVariance(), 0.6, 1e-12);
  const Eigen::MatrixXd* scatter = rest.FindScatter({Emotion::kNeutral, CellGender::kMixt, Intensity::kNone});
  ASSERT_NE(scatter, nullptr);
  EXPECT_NEAR((*scatter)(0, 1) / (rest.CellCount({Emotion::kNeutral, CellGender::kMixt, Intensity::kNone}) - 1), -0.2, 1e-12);
}

TEST(TimelineRules, WithoutANeutralFrameTheMostNeutralTenthMakesTheNeutral) {
  // 30 measured frames, none at 0.5, and two not measured: the 3 most neutral.
  std::vector<double> p(32);
  for (std::size_t k = 0; k < p.size(); ++k) p[k] = 0.01 * static_cast<double>((k * 7) % 30);  // 0 .. 0.29, each once
  p[5] = std::nan("");
  p[20] = std::nan("");
  // Values: k with (7k mod 30) = 29, 28, 27 -> k = 17, 4, 21 (and 47, ... out of range); 20 is NaN,
  // so the order of the highest is 17 (0.29), 4 (0.28), 21 (0.27): 30 measured -> 3 frames.
  EXPECT_EQ(NeutralFrames(p), (std::vector<std::size_t>{4, 17, 21}));
  // Any frame at 0.5 or more: those alone, every one of them.
  p[9] = 0.5;
  p[30] = 0.9;
  EXPECT_EQ(NeutralFrames(p), (std::vector<std::size_t>{9, 30}));
  // A handful of frames: at least one, the earlier of equals.
  EXPECT_EQ(NeutralFrames({0.2, 0.3, 0.3, 0.1}), (std::vector<std::size_t>{1}));
  EXPECT_TRUE(NeutralFrames({std::nan("")}).empty());
}

// The apex rule, written again from the header: of the run's frames, the one
// whose FAP norm averaged over the measured frames among the 5 around it
// (inside the run) is largest, the first of equals; when none of the run was
// measured, the highest filtered posterior (the first of equals).
std::size_t ReferenceApex(const std::vector<TimelineFrame>& f, std::size_t onset, std::size_t offset, Emotion e) {
  std::size_t apex = onset;
  double best = -1;
  bool any = false;
  for (std::size_t j = onset; j <= offset; ++j) {
    double sum = 0;
    int n = 0;
    for (long i = static_cast<long>(j) - 2; i <= static_cast<long>(j) + 2; ++i) {
      if (i < static_cast<long>(onset) || i > static_cast<long>(offset) || !f[static_cast<std::size_t>(i)].classified) continue;
      const Eigen::VectorXd& x = f[static_cast<std::size_t>(i)].faps;
      double sq = 0;
      for (Eigen::Index k = 0; k < x.size(); ++k) sq += std::isnan(x[k]) ? 0.0 : x[k] * x[k];
      sum += std::sqrt(sq);
      ++n;
    }
    if (n > 0 && sum / n > best) best = sum / n, apex = j, any = true;
  }
  if (any) return apex;
  for (std::size_t j = onset; j <= offset; ++j) {
    if (f[j].filtered[static_cast<std::size_t>(e)] > f[apex].filtered[static_cast<std::size_t>(e)]) apex = j;
  }
  return apex;
}

TEST(TimelineRules, TheApexOfEveryEventIsTheReferenceRulesOnRandomRuns) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<TimelineFrame> frames(5 + rng() % 40);
    Emotion e = Emotion::kJoy;
    for (auto& f : frames) {
      if (u(rng) < 0.15) e = static_cast<Emotion>(rng() % kNumEmotions);
      f.emotion = e;
      f.classified = u(rng) < (trial % 3 == 0 ? 0.2 : 0.8);
      f.faps = Eigen::VectorXd::Zero(3);
      for (Eigen::Index k = 0; k < 3; ++k) f.faps[k] = u(rng) < 0.1 ? std::nan("") : 10 * u(rng) - 5;
      for (double& p : f.filtered) p = std::round(4 * u(rng)) / 4;  // ties on purpose
    }
    const std::vector<TimelineEvent> events = FindEvents(frames);
    std::size_t expected_events = 0;
    for (std::size_t k = 0; k < frames.size();) {
      std::size_t end = k;
      while (end + 1 < frames.size() && frames[end + 1].emotion == frames[k].emotion) ++end;
      if (frames[k].emotion != Emotion::kNeutral) {
        ASSERT_LT(expected_events, events.size()) << "trial " << trial;
        const TimelineEvent& ev = events[expected_events++];
        EXPECT_EQ(ev.emotion, frames[k].emotion);
        EXPECT_EQ(ev.onset, k);
        EXPECT_EQ(ev.offset, end);
        EXPECT_EQ(ev.apex, ReferenceApex(frames, k, end, frames[k].emotion)) << "trial " << trial << " run " << k << ".." << end;
        EXPECT_EQ(ev.peak, frames[ev.apex].filtered[static_cast<std::size_t>(ev.emotion)]);
      }
      k = end + 1;
    }
    EXPECT_EQ(events.size(), expected_events) << "trial " << trial;
  }
}


// The estimators' two forms (timeline/neutral.hpp), by hand.
TEST(NeutralEstimators, FirstKOfflineTakesTheFirstKFacesAndIncrementallyThoseArrivedSoFar) {
  EXPECT_EQ(FirstFrames({2, 5, 7, 9}, 3)->Offline(), (std::vector<std::size_t>{2, 5, 7}));
  EXPECT_EQ(FirstFrames({2, 5}, 3)->Offline(), (std::vector<std::size_t>{2, 5}));
  const auto first = FirstFrames({2, 5, 7, 9}, 2);
  EXPECT_EQ(first->Add(2), (std::vector<std::size_t>{2}));
  EXPECT_EQ(first->Add(5), (std::vector<std::size_t>{2, 5}));
  EXPECT_EQ(first->Add(7), (std::vector<std::size_t>{2, 5}));
}

TEST(NeutralEstimators, AutoIncrementallyTakesTheLikelyNeutralSoFarElseTheMostNeutralElseTheFirstFace) {
  const double nan = std::nan("");
  const auto most = MostNeutralFrames({nan, 0.2, nan, 0.4, 0.7, 0.1, 0.9, 0.4});
  EXPECT_EQ(most->Add(0), (std::vector<std::size_t>{0}));  // nothing measured yet: the first face
  EXPECT_EQ(most->Add(1), (std::vector<std::size_t>{1}));
  EXPECT_EQ(most->Add(2), (std::vector<std::size_t>{1}));  // not measured: no change
  EXPECT_EQ(most->Add(3), (std::vector<std::size_t>{3}));  // the most neutral so far
  EXPECT_EQ(most->Add(4), (std::vector<std::size_t>{4}));  // at least 0.5
  EXPECT_EQ(most->Add(5), (std::vector<std::size_t>{4}));
  EXPECT_EQ(most->Add(6), (std::vector<std::size_t>{4, 6}));
  EXPECT_EQ(most->Add(7), (std::vector<std::size_t>{4, 6}));
  EXPECT_EQ(most->Offline(), (std::vector<std::size_t>{4, 6}));
  const auto equal = MostNeutralFrames({0.3, 0.3});
  EXPECT_EQ(equal->Add(0), (std::vector<std::size_t>{0}));
  EXPECT_EQ(equal->Add(1), (std::vector<std::size_t>{0}));  // the earlier of equals
}

// An estimator whose choice grows by one frame at every face: the rule of
// re-estimation, worked out by hand. Every set up to 16 frames is an
// estimate; after one of L frames, the next is at the first size s with
// 8 (s - L) >= s: 19, 22, 26, 30, 35, 40.
class Growing final : public NeutralEstimator {
 public:
  std::vector<std::size_t> Offline() const override { return chosen_; }
  std::vector<std::size_t> Add(std::size_t k) override {
    chosen_.push_back(k);
    return chosen_;
  }

 private:
  std::vector<std::size_t> chosen_;
};

TEST(NeutralEstimators, AStreamReEstimatesWhenTheSetHasGrownByAnEighth) {
  Sequence seq;
  seq.source = "s";
  seq.frames.resize(41);  // frame 0 without a face, then 40 with one
  for (std::size_t k = 1; k < seq.frames.size(); ++k) {
    seq.frames[k].landmarks.points = Eigen::Matrix2Xd::Random(2, 68) * 100;
    seq.frames[k].landmarks.points.row(0).array() += static_cast<double>(k);
  }
  Growing growing;
  const Neutrals n = EstimateNeutrals(seq, growing, true);
  std::vector<std::size_t> sizes;
  for (const auto& m : n.made_of) sizes.push_back(m.size());
  std::vector<std::size_t> want;
  for (std::size_t s = 1; s <= 16; ++s) want.push_back(s);
  for (std::size_t s : {19, 22, 26, 30, 35, 40}) want.push_back(s);
  EXPECT_EQ(sizes, want);
  ASSERT_EQ(n.faces.size(), want.size());
  ASSERT_EQ(n.of_frame.size(), seq.frames.size());
  EXPECT_EQ(n.of_frame[0], 0u);   // before the first face: the first estimate
  EXPECT_EQ(n.of_frame[16], 15u); // the 16th face, the 16th estimate
  EXPECT_EQ(n.of_frame[18], 15u); // 18 faces: still the one of 16
  EXPECT_EQ(n.of_frame[19], 16u);
  EXPECT_EQ(n.of_frame[40], 21u);
  // Each estimate is made of the frames so far (the last 256 of them), which sees none ahead.
  EXPECT_EQ(n.made_of[16].front(), 1u);
  EXPECT_EQ(n.made_of[16].back(), 19u);
  // Offline: one neutral of every frame chosen.
  Growing all;
  for (std::size_t k = 1; k <= 40; ++k) all.Add(k);
  const Neutrals offline = EstimateNeutrals(seq, all, false);
  ASSERT_EQ(offline.faces.size(), 1u);
  EXPECT_TRUE(offline.of_frame.empty());
  EXPECT_EQ(offline.made_of[0].size(), 40u);
}

TEST(NeutralEstimators, AStreamsNeutralIsTheMedianOfItsLast256Frames) {
  Sequence seq;
  seq.source = "s";
  seq.frames.resize(300);
  const Eigen::Matrix2Xd face = Eigen::Matrix2Xd::Random(2, 68) * 100;
  for (std::size_t k = 0; k < seq.frames.size(); ++k) seq.frames[k].landmarks.points = face;
  Growing growing;
  const Neutrals n = EstimateNeutrals(seq, growing, true);
  EXPECT_EQ(n.made_of.back().size(), 256u);
  EXPECT_EQ(n.made_of.back().back() - n.made_of.back().front(), 255u);  // the 256 latest, consecutive frames
  // After 40 (above), 8 (s - L) >= min(s, 256) gives estimates at 46, 53, 61, 70, 80, 92, 106, 122, 140,
  // 160, 183, 210, 240, then 240 + 256 / 8 = 272; the next would be at 304 > 300.
  EXPECT_EQ(n.made_of.back().back(), 271u);
  EXPECT_EQ(n.faces.size(), 16u + 6u + 14u);
  EXPECT_NEAR((n.faces.back().points - face).cwiseAbs().maxCoeff(), 0.0, 1e-9);  // identical faces: the median is the face
}

}  // namespace
}  // namespace fapbayes

// Timelines: the sticky HMM against hand computations, events, OpenFace
// sequences with gaps, and synthetic sequences from scripts end to end
// (the labels of the script against the filtered timeline).
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>
#include <sstream>

#include <opencv2/imgcodecs.hpp>

#include "measure/neutral_face.hpp"
#include "plot/plot.hpp"
#include "model/model_io.hpp"
#include "synth/animation.hpp"
#include "synth/sequence_synth.hpp"
#include "test_util.hpp"
#include "timeline/hmm.hpp"
#include "timeline/sequence.hpp"
#include "timeline/timeline.hpp"

namespace fapbayes {
namespace {

using test::RunCli;
using test::TempDir;
using test::WriteText;

Eigen::MatrixXd Log(std::initializer_list<std::initializer_list<double>> rows) {
  Eigen::MatrixXd m(static_cast<Eigen::Index>(rows.size()), static_cast<Eigen::Index>(rows.begin()->size()));
  Eigen::Index r = 0;
  for (const auto& row : rows) {
    Eigen::Index c = 0;
    for (double v : row) m(r, c++) = std::log(v);
    ++r;
  }
  return m;
}

// Two states, stay 0.9 per second, frames at 0 and 1 s; emissions (0.8, 0.2) and (0.3, 0.7).
// Forward: a0 = (0.8, 0.2); predicted (0.74, 0.26); times e1 = (0.222, 0.182) -> (0.5495, 0.4505).
// Backward into frame 0: A e1 = (0.9*0.3 + 0.1*0.7, 0.1*0.3 + 0.9*0.7) = (0.34, 0.66);
// smoothed frame 0 = (0.8*0.34, 0.2*0.66) / 0.404 = (0.6733, 0.3267).
TEST(TemporalFilter, ForwardBackwardOfTwoFramesByHand) {
  const Eigen::MatrixXd e = Log({{0.8, 0.2}, {0.3, 0.7}});
  const Eigen::MatrixXd p = SmoothPosteriors(e, {0.0, 1.0}, {0.9});
  EXPECT_NEAR(p(0, 0), 0.272 / 0.404, 1e-12);
  EXPECT_NEAR(p(1, 0), 0.222 / 0.404, 1e-12);
  EXPECT_NEAR(p(0, 1) + p(0, 0), 1.0, 1e-12);
  // Half a second apart: stay 0.9^0.5 = 0.948683.
  const double s = std::sqrt(0.9);
  const Eigen::MatrixXd h = SmoothPosteriors(e, {0.0, 0.5}, {0.9});
  const double b0 = s * 0.3 + (1 - s) * 0.7, b1 = (1 - s) * 0.3 + s * 0.7;
  EXPECT_NEAR(h(0, 0), 0.8 * b0 / (0.8 * b0 + 0.2 * b1), 1e-12);
  // The forward filter (lag 0) at frame 1 is the smoothed one; at frame 0 it is the emission alone.
  const Eigen::MatrixXd f = FixedLagPosteriors(e, {0.0, 1.0}, {0.9}, 0);
  EXPECT_NEAR(f(0, 0), 0.8, 1e-12);
  EXPECT_NEAR(f(1, 0), 0.222 / 0.404, 1e-12);
  const Eigen::MatrixXd whole = FixedLagPosteriors(e, {0.0, 1.0}, {0.9}, 5);
  EXPECT_NEAR((whole - p).cwiseAbs().maxCoeff(), 0.0, 1e-12);
}

// Three states: leaving a state goes to each other one with (1 - stay) / 2.
// A flat first frame, then a certain second one: P(state_0) = A row of the second's state.
TEST(TemporalFilter, TheOtherStatesShareWhatIsLeftAndGapsCarryTheState) {
  Eigen::MatrixXd e(2, 3);
  e.row(0).setConstant(std::nan(""));  // a frame without a face
  e.row(1) << std::log(1.0), -INFINITY, -INFINITY;
  const Eigen::MatrixXd p = SmoothPosteriors(e, {0.0, 2.0}, {0.8});
  const double stay = 0.8 * 0.8;
  EXPECT_NEAR(p(0, 0), stay, 1e-12);
  EXPECT_NEAR(p(0, 1), (1 - stay) / 2, 1e-12);
  EXPECT_NEAR(p(0, 2), (1 - stay) / 2, 1e-12);
  EXPECT_NEAR(p(1, 0), 1.0, 1e-12);
  EXPECT_THROW(SmoothPosteriors(e, {1.0, 0.5}, {0.8}), std::invalid_argument);
  EXPECT_THROW(SmoothPosteriors(e, {0.0, 1.0}, {1.0}), std::invalid_argument);
}

TEST(TemporalFilter, EventsAreRunsOfOneEmotionWithTheirApex) {
  std::vector<TimelineFrame> f(9);
  const Emotion N = Emotion::kNeutral, J = Emotion::kJoy, S = Emotion::kSurprise;
  const std::vector<Emotion> labels = {N, N, J, J, J, J, N, S, S};
  const std::vector<double> norm = {0, 0, 10, 30, 50, 20, 0, 5, 9};
  for (std::size_t k = 0; k < f.size(); ++k) {
    f[k].time = 0.1 * static_cast<double>(k);
    f[k].emotion = labels[k];
    f[k].classified = true;
    f[k].faps = Eigen::VectorXd::Constant(4, norm[k] / 2);  // norm = value * 2
    f[k].filtered[static_cast<std::size_t>(labels[k])] = 0.9;
  }
  const std::vector<TimelineEvent> ev = FindEvents(f);
  ASSERT_EQ(ev.size(), 2u);
  EXPECT_EQ(ev[0].emotion, J);
  EXPECT_EQ(ev[0].onset, 2u);
  EXPECT_EQ(ev[0].offset, 5u);
  // the 5-frame averages of the norms within the run: 30, 27.5, 27.5, 33.3 at frames 2..5 -> frame 5
  EXPECT_EQ(ev[0].apex, 5u);
  EXPECT_EQ(ev[1].emotion, S);
  EXPECT_EQ(ev[1].onset, 7u);
  EXPECT_EQ(ev[1].offset, 8u);
}

TEST(Sequences, OpenFaceCsvKeepsGapsAndUsesTimestamps) {
  TempDir dir;
  std::string csv = "frame, face_id, timestamp, confidence, success";
  for (int k = 0; k < 68; ++k) csv += ", x_" + std::to_string(k);
  for (int k = 0; k < 68; ++k) csv += ", y_" + std::to_string(k);
  csv += "\n";
  const auto row = [&](int frame, double t, int success) {
    std::string r = std::to_string(frame) + ", 0, " + std::to_string(t) + ", 0.97, " + std::to_string(success);
    for (int k = 0; k < 68; ++k) r += ", " + std::to_string(100 + k);
    for (int k = 0; k < 68; ++k) r += ", " + std::to_string(200 + (k % 7));
    return r + "\n";
  };
  csv += row(1, 0.0, 1) + row(2, 0.04, 0) + row(3, 0.08, 0) + row(4, 0.125, 1);
  WriteText(dir / "video.csv", csv);
  const std::vector<Sequence> s = ReadSequences(dir / "video.csv", 30.0);
  ASSERT_EQ(s.size(), 1u);
  ASSERT_EQ(s[0].frames.size(), 4u);
  EXPECT_TRUE(s[0].timestamps);
  EXPECT_EQ(s[0].frames[1].status, FrameStatus::kMissing);
  EXPECT_FALSE(s[0].frames[2].has_face());
  EXPECT_TRUE(s[0].frames[3].has_face());
  EXPECT_DOUBLE_EQ(s[0].frames[3].time, 0.125);  // the file's, not 3 / 30
  EXPECT_DOUBLE_EQ(s[0].frames[3].fit, 0.97);
  EXPECT_DOUBLE_EQ(s[0].frames[3].landmarks.points(0, 5), 105.0);
  // The CLI's timeline reports the gaps as rows with status missing and no raw posteriors.
  const auto r = RunCli({"timeline", dir / "video.csv", "--neutral", "first", "-o", dir / "t.csv"});
  ASSERT_EQ(r.status, 0) << r.err;
  std::istringstream lines(test::ReadAll(dir / "t.csv"));
  std::string header, line;
  std::getline(lines, header);
  std::vector<std::string> statuses;
  while (std::getline(lines, line)) statuses.push_back(line);
  ASSERT_EQ(statuses.size(), 4u);
  EXPECT_NE(statuses[1].find(",2,0.04,missing,"), std::string::npos) << statuses[1];
  EXPECT_NE(statuses[3].find(",4,0.125,read,0.97,"), std::string::npos) << statuses[3];
  // A file that goes back in time is an error naming it and the frame.
  WriteText(dir / "back.csv", csv.substr(0, csv.find('\n') + 1) + row(1, 0.5, 1) + row(2, 0.25, 1));
  test::ExpectInputError([&] { ReadSequences(dir / "back.csv", 30.0); }, {"back.csv", "frame 2", "back in time"});
}

struct Scored {
  double filtered = 0, raw = 0;
  std::vector<TimelineEvent> events;
  Timeline timeline;
};

// A script's sequence through the timeline (as a stream when lag >= 0; its
// first max_frames frames only when given); accuracy over the frames
// outside the transitions' central halves.
Scored RunScript(const std::string& script, const NeutralSpec& neutral, std::uint64_t seed, int lag = -1, std::size_t max_frames = 0) {
  const Model own = ReadModel(DefaultModelPath());
  const Model mean = ReadModel(DefaultMeanNeutralModelPath());
  AnimationOptions ao;
  ao.seed = seed;
  const Animation a = Animate(own, ParseScript(script, "script"), ao, "model");
  SequenceSynthOptions so;
  so.seed = seed;
  so.noise = 0.5;
  const SyntheticSequence s = SynthesizeSequence(a, ReadNeutralFace(DefaultNeutralFacePath()), so);
  Sequence seq;
  seq.source = "synthetic";
  for (std::size_t k = 0; k < s.frames.size(); ++k) {
    SequenceFrame f;
    f.frame = static_cast<long>(k) + 1;
    f.time = s.times[k];
    f.landmarks = s.frames[k];
    seq.frames.push_back(f);
  }
  if (max_frames) seq.frames.resize(max_frames);
  const auto own_c = MakeClassifier(WithNeutralAtRest(own, "own"), {}, "own");
  const auto mean_c = MakeClassifier(mean, {}, "mean");
  TimelineOptions o;
  o.neutral = neutral;
  o.lag = lag;
  Scored out;
  out.timeline = RunTimeline(seq, own_c.get(), mean_c.get(), MeanFaceReference().landmarks(), o);
  std::size_t n = 0, filtered = 0, raw = 0;
  for (std::size_t k = 0; k < seq.frames.size(); ++k) {
    if (s.in_transition[k]) continue;
    const TimelineFrame& f = out.timeline.frames[k];
    ++n;
    filtered += f.emotion == s.truth[k];
    std::size_t best = 0;
    for (std::size_t c = 1; c < kNumEmotions; ++c) best = f.raw[c] > f.raw[best] ? c : best;
    raw += f.classified && static_cast<Emotion>(best) == s.truth[k];
  }
  out.filtered = static_cast<double>(filtered) / static_cast<double>(n);
  out.raw = static_cast<double>(raw) / static_cast<double>(n);
  out.events = out.timeline.events;
  return out;
}

// Each neutral kind loads the models it needs, and only those; a model of the other reference is refused, named.
TEST(TimelineModels, EachNeutralLoadsTheModelsItNeedsOfTheRightReference) {
  int own_loads = 0, mean_loads = 0;
  const ModelSource own{[&] { ++own_loads; return ReadModel(DefaultModelPath()); }, "own.json"};
  const ModelSource mean{[&] { ++mean_loads; return ReadModel(DefaultMeanNeutralModelPath()); }, "mean.json"};
  const TimelineClassifiers first = MakeTimelineClassifiers(ParseNeutralSpec("first"), own, mean, "", {});
  EXPECT_TRUE(first.own && !first.mean);
  EXPECT_EQ(first.mean_face.size(), 0u);
  EXPECT_EQ(mean_loads, 0);
  const TimelineClassifiers m = MakeTimelineClassifiers(ParseNeutralSpec("mean"), own, mean, "", {});
  EXPECT_TRUE(!m.own && m.mean);
  EXPECT_EQ(m.mean_face.size(), 68u);
  EXPECT_EQ(own_loads, 1);
  const TimelineClassifiers a = MakeTimelineClassifiers(ParseNeutralSpec("auto"), own, mean, "", {});
  EXPECT_TRUE(a.own && a.mean);
  EXPECT_EQ(a.own->model().Emotions().size(), 7u);  // the neutral class at rest added
  // Swapped: each refused, naming the file given.
  const auto refused = [&](const char* spec, const ModelSource& o, const ModelSource& mm, const std::string& want) {
    try {
      MakeTimelineClassifiers(ParseNeutralSpec(spec), o, mm, "", {});
      ADD_FAILURE() << spec << ": accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(want), std::string::npos) << e.what();
    }
  };
  refused("first", mean, own, "mean.json: holds mean-neutral statistics; the own-neutral model is needed here");
  refused("mean", mean, own, "own.json: holds own-neutral statistics; the mean-neutral model is needed here");
  // The CLI says the same, exit 1.
  const auto r = RunCli({"timeline", "--neutral", "first", "--model", DefaultMeanNeutralModelPath(), "x.csv"});
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find(DefaultMeanNeutralModelPath() + ": holds mean-neutral statistics"), std::string::npos) << r.err;
}

TEST(SyntheticSequences, TheFilteredTimelineFollowsTheScript) {
  const std::string script =
      "neutral@0 anger:strong@1 neutral@2 disgust:strong@3 neutral@4 fear:strong@5 neutral@6 joy:strong@7 neutral@8 "
      "sadness:strong@9 neutral@10 surprise:strong@11 neutral@12";
  // The scripted emotions and the times of their keys, typed from the script.
  const std::vector<std::pair<Emotion, double>> keys = {{Emotion::kAnger, 1},   {Emotion::kDisgust, 3}, {Emotion::kFear, 5},
                                                        {Emotion::kJoy, 7},     {Emotion::kSadness, 9}, {Emotion::kSurprise, 11}};
  for (const std::string spec : {"auto", "first", "first:5", "mean"}) {
    for (std::uint64_t seed : {1u, 2u}) {
      const Scored r = RunScript(script, ParseNeutralSpec(spec), seed);
      EXPECT_GE(r.filtered, 0.95) << spec << " seed " << seed;
      EXPECT_GE(r.filtered, r.raw) << spec << " seed " << seed;
      for (const auto& [emotion, time] : keys) {
        bool found = false;
        for (const TimelineEvent& e : r.events) {
          const double apex = r.timeline.frames[e.apex].time;
          found = found || (e.emotion == emotion && r.timeline.frames[e.onset].time < time && r.timeline.frames[e.offset].time > time &&
                            std::abs(apex - time) <= 0.3);
        }
        EXPECT_TRUE(found) << Name(emotion) << " at " << time << " s, " << spec << " seed " << seed;
      }
      EXPECT_EQ(r.events.size(), keys.size()) << spec << " seed " << seed;
      if (spec == "auto") {
        EXPECT_FALSE(r.timeline.neutral_frames.empty());
      }
    }
  }
}

// Streams: the neutral is re-estimated as frames arrive. A stream's past
// does not depend on its future (the first half alone gives the same
// rows), the first frame's neutral is made of that frame alone, every
// frame reports the frames of its neutral, and the labels still follow
// the script. Offline, every frame's neutral is the one made of the
// frames marked.
TEST(SyntheticSequences, StreamsReestimateTheNeutralAsFramesArrive) {
  const std::string script = "neutral@0 joy:strong@1.5 neutral@3 surprise:strong@4.5 neutral@6 sadness:strong@7.5 neutral@9";
  for (const std::string spec : {"auto", "first:5"}) {
    for (int lag : {0, 5}) {
      const Scored whole = RunScript(script, ParseNeutralSpec(spec), 3, lag);
      EXPECT_GE(whole.filtered, 0.95) << spec << " lag " << lag;
      EXPECT_EQ(whole.events.size(), 3u) << spec << " lag " << lag;
      const std::vector<TimelineFrame>& f = whole.timeline.frames;
      ASSERT_GT(f.size(), 200u);
      EXPECT_EQ(f[0].neutral_n, 1) << spec;
      std::set<long> marked;
      for (const TimelineFrame& x : f) {
        if (x.neutral_used) marked.insert(x.frame);
      }
      EXPECT_EQ(marked, std::set<long>(whole.timeline.neutral_frames.begin(), whole.timeline.neutral_frames.end()));
      int grew = 0;
      for (std::size_t k = 1; k < f.size(); ++k) grew += f[k].neutral_n > f[k - 1].neutral_n;
      EXPECT_GE(grew, spec == "auto" ? 10 : 4) << spec << ": re-estimated as frames arrive";
      if (spec == "first:5") {
        EXPECT_EQ(f.back().neutral_n, 5);
      }
      if (lag != 0) continue;
      const std::size_t half = f.size() / 2;
      const Scored first = RunScript(script, ParseNeutralSpec(spec), 3, lag, half);
      ASSERT_EQ(first.timeline.frames.size(), half);
      for (std::size_t k = 0; k < half; ++k) {
        const TimelineFrame& a = first.timeline.frames[k];
        EXPECT_EQ(a.neutral_n, f[k].neutral_n) << spec << " frame " << k;
        for (std::size_t c = 0; c < kNumEmotions; ++c) {
          ASSERT_NEAR(a.filtered[c], f[k].filtered[c], 1e-12) << spec << " frame " << k;
          ASSERT_NEAR(a.raw[c], f[k].raw[c], 1e-12) << spec << " frame " << k;
        }
      }
    }
  }
  const Scored offline = RunScript(script, ParseNeutralSpec("auto"), 3);
  const auto n = static_cast<int>(offline.timeline.neutral_frames.size());
  ASSERT_GT(n, 10);
  int marked = 0;
  for (const TimelineFrame& x : offline.timeline.frames) {
    EXPECT_EQ(x.neutral_n, n);
    marked += x.neutral_used;
  }
  EXPECT_EQ(marked, n);
}

// Thousands of neutral frames: the median takes 1001 of them, evenly
// spaced. 1000 frames of the mean face, then 2000 with the lower lip 3
// pixels lower: two thirds of an even sample are the second shape, so the
// neutral is it, and its frames measure 0 (the first 1001 frames would
// have made the first shape the neutral).
TEST(SyntheticSequences, TheNeutralOfThousandsOfFramesIsTheirMedian) {
  const LandmarkSet a = MeanFaceReference().landmarks();
  LandmarkSet b = a;
  for (int p : {56, 57, 58, 65, 66, 67}) b.points(1, p) += 3.0;  // image y down: the lower lip lower
  Sequence seq;
  seq.source = "thousands";
  for (int k = 0; k < 3000; ++k) {
    SequenceFrame f;
    f.frame = k + 1;
    f.time = k / 25.0;
    f.landmarks = k < 1000 ? a : b;
    seq.frames.push_back(f);
  }
  const auto own = MakeClassifier(WithNeutralAtRest(ReadModel(DefaultModelPath()), "own"), {}, "own");
  const auto mean = MakeClassifier(ReadModel(DefaultMeanNeutralModelPath()), {}, "mean");
  TimelineOptions o;
  const Timeline t = RunTimeline(seq, own.get(), mean.get(), a, o);
  ASSERT_EQ(t.neutral_frames.size(), 3000u) << "every frame at rest is a neutral frame";
  ASSERT_TRUE(t.frames[2000].classified && t.frames[10].classified);
  EXPECT_LT(t.frames[2000].faps.cwiseAbs().maxCoeff(), 1e-6) << "the second shape is the neutral";
  EXPECT_GT(t.frames[10].faps.cwiseAbs().maxCoeff(), 10.0) << "the first shape is 3 pixels of lip away from it";

  // As a stream, 20 frames of the first shape then 300 of the second: the
  // first frames are measured against an estimate made of the first shape
  // (0 there), the last ones against one the second shape dominates (0 there).
  seq.frames.resize(320);
  for (std::size_t k = 0; k < seq.frames.size(); ++k) seq.frames[k].landmarks = k < 20 ? a : b;
  o.lag = 0;
  const Timeline stream = RunTimeline(seq, own.get(), mean.get(), a, o);
  ASSERT_TRUE(stream.frames[10].classified && stream.frames.back().classified);
  EXPECT_LT(stream.frames[10].faps.cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_LT(stream.frames.back().faps.cwiseAbs().maxCoeff(), 1e-6) << "the last frames' neutral is the second shape";
  EXPECT_GT(stream.frames[25].faps.cwiseAbs().maxCoeff(), 10.0) << "just after the change, the neutral is still the first shape";
}

// Mild expressions, against the person's own neutral (estimated, or the first frames).
TEST(SyntheticSequences, MildExpressionsAgainstTheOwnNeutral) {
  const std::string script = "neutral@0 joy:mild@1 neutral@2 sadness:mild@3 neutral@4 fear:mild@5 neutral@6 anger:mild@7 neutral@8";
  for (const std::string spec : {"auto", "first:5"}) {
    for (std::uint64_t seed : {1u, 2u, 3u}) {
      const Scored r = RunScript(script, ParseNeutralSpec(spec), seed);
      EXPECT_GE(r.filtered, 0.95) << spec << " seed " << seed;
      EXPECT_GE(r.filtered, r.raw) << spec << " seed " << seed;
      EXPECT_EQ(r.events.size(), 4u) << spec << " seed " << seed;
    }
  }
}

// The picture: at each time the bands stack the filtered posteriors, so
// the middle of the band area is joy's colour at joy's key and neutral's
// at rest; the events are marked above.
TEST(SyntheticSequences, ThePlotShowsTheClassOfEachTime) {
  TempDir dir;
  ASSERT_EQ(RunCli({"animate", "neutral@0", "joy:strong@1", "neutral@2", "--landmarks", dir / "seq.csv", "--no-motion"}).status, 0);
  const auto r = RunCli({"timeline", dir / "seq.csv", "--plot", dir / "t.png", "-o", dir / "t.csv"});
  ASSERT_EQ(r.status, 0) << r.err;
  const cv::Mat img = cv::imread(dir / "t.png");
  ASSERT_FALSE(img.empty());
  ASSERT_EQ(img.cols, 1400);
  // The band area: from x = 80 to 1370 for 0..2 s, rows 104..343 (title, legend, event row above).
  const auto at = [&](double t) {
    const int x = static_cast<int>(80 + t / 2.0 * (1370 - 80));
    const cv::Vec3b p = img.at<cv::Vec3b>(104 + 120, x);
    return std::array<int, 3>{p[0], p[1], p[2]};
  };
  EXPECT_EQ(at(1.0), BandColour(3, 7));  // joy, the fourth class
  EXPECT_EQ(at(0.1), BandColour(6, 7));  // neutral
  EXPECT_EQ(at(1.9), BandColour(6, 7));
  EXPECT_EQ(RunCli({"timeline", dir / "seq.csv", "--plot", dir / "no-such-folder/t.png"}).status, 2);
}

// The CLI on many inputs: each sharded part is a subset, and the parts together are the whole.
TEST(SyntheticSequences, ShardsTogetherAreTheWhole) {
  TempDir dir;
  std::filesystem::create_directories(dir / "in");
  for (int k = 0; k < 5; ++k) {
    const auto r = RunCli({"animate", "neutral@0", k % 2 ? "joy:strong@0.6" : "surprise:strong@0.6", "neutral@1.2", "--landmarks",
                           dir / ("in/seq" + std::to_string(k) + ".csv"), "--seed", std::to_string(k + 1)});
    ASSERT_EQ(r.status, 0) << r.err;
  }
  const auto whole = RunCli({"timeline", dir / "in", "-o", dir / "whole.csv"});
  ASSERT_EQ(whole.status, 0) << whole.err;
  std::multiset<std::string> parts;
  std::string header;
  for (int k = 1; k <= 3; ++k) {
    const std::string out = dir / ("part" + std::to_string(k) + ".csv");
    const auto r = RunCli({"timeline", dir / "in", "--shard", std::to_string(k) + "/3", "-o", out});
    ASSERT_EQ(r.status, 0) << r.err;
    std::istringstream in(test::ReadAll(out));
    std::string line;
    std::getline(in, header);
    while (std::getline(in, line)) parts.insert(line);
  }
  std::istringstream in(test::ReadAll(dir / "whole.csv"));
  std::string line, whole_header;
  std::getline(in, whole_header);
  std::multiset<std::string> all;
  while (std::getline(in, line)) all.insert(line);
  EXPECT_EQ(header, whole_header);
  EXPECT_EQ(all.size(), 5u * 31u);
  EXPECT_TRUE(parts == all);
  EXPECT_EQ(RunCli({"timeline", dir / "in", "--shard", "4/3"}).status, 2);
  EXPECT_EQ(RunCli({"timeline", dir / "in", "--shard", "1"}).status, 2);
}

}  // namespace
}  // namespace fapbayes

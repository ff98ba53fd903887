#include "timeline/timeline.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>

#include "core/error.hpp"
#include "core/text.hpp"
#include "landmarks/landmark_io.hpp"
#include "measure/fap_source.hpp"
#include "measure/neutral_face.hpp"
#include "model/covariance.hpp"
#include "mpeg4/faps.hpp"
#include "mpeg4/ibug68.hpp"

namespace fapbayes {

Model WithNeutralAtRest(const Model& model, const std::string& where) {
  for (const auto& [key, cell] : model.cells()) {
    if (key.emotion == Emotion::kNeutral) return model;
  }
  const Intensity i = model.HasIntensity(Intensity::kMild) ? Intensity::kMild : Intensity::kStrong;
  const PooledCovariance pooled = PoolCovariance(model, i, VarianceEstimate::kSample, where);
  // Two samples' worth: the class's spread is the pool's, and adding it to the pool leaves the pool of i as it was.
  constexpr double n = 2;
  Model out = model;
  const CellKey key{Emotion::kNeutral, CellGender::kMixt, Intensity::kNone};
  for (int f = 0; f < model.num_faps(); ++f) {
    const double var = pooled.covariance(f, f);
    out.SetStats(key, f, FapStats{n, 0.0, var * (n - 1), std::sqrt(var)});
  }
  out.SetScatter(key, pooled.covariance * (n - 1));
  if (model.has_counts()) {  // trained priors: as many as an average emotion
    double total = 0;
    std::vector<Emotion> emotions = model.Emotions();
    for (const auto& [k, c] : model.counts()) total += c;
    out.SetCount(Emotion::kNeutral, Intensity::kNone, total / static_cast<double>(std::max<std::size_t>(1, emotions.size())));
  }
  return out;
}

TimelineClassifiers MakeTimelineClassifiers(const NeutralSpec& spec, const ModelSource& own, const ModelSource& mean, const std::string& mean_face_path,
                                            const ClassifierOptions& options) {
  const auto load = [](const ModelSource& source, Reference want) {
    Model m = source.load();
    if (m.provenance.reference != want) {
      throw InputError(source.where, "holds " + std::string(Name(m.provenance.reference)) + " statistics; the " + std::string(Name(want)) + " model is needed here");
    }
    return m;
  };
  TimelineClassifiers out;
  if (spec.kind != NeutralSpec::Kind::kMean) out.own = MakeClassifier(WithNeutralAtRest(load(own, Reference::kOwnNeutral), own.where), options, own.where);
  if (spec.kind == NeutralSpec::Kind::kMean || spec.kind == NeutralSpec::Kind::kAuto) {
    out.mean = MakeClassifier(load(mean, Reference::kMeanNeutral), options, mean.where);
    out.mean_face = MeanFaceReference(mean_face_path.empty() ? DefaultNeutralFacePath() : mean_face_path).landmarks();
  }
  return out;
}

namespace {

struct Classified {
  std::vector<Eigen::VectorXd> values;  // per frame (empty when not measured)
  RowPredictions predictions;           // per frame
};

// The frames of a sequence that have a face, as samples (SampleSource):
// frame k's neutral is neutrals[neutral_of[k]] (every frame's neutrals[0]
// when neutral_of is empty), its id "<source> frame <n>". current() is the
// index of the frame being handed out (or failing).
class SequenceSamples : public SampleSource {
 public:
  SequenceSamples(const Sequence& seq, const std::vector<LandmarkSet>& neutrals, const std::vector<std::size_t>& neutral_of)
      : seq_(seq), neutrals_(neutrals), neutral_of_(neutral_of) {}
  std::size_t current() const { return current_; }
  BatchSummary ForEach(const BatchOptions& options, const std::function<void(const Sample&)>& fn) override {
    Sample s;  // one sample, its buffers reused frame after frame
    s.ref.subject = seq_.source;
    s.ref.neutral = seq_.source + " (neutral)";
    s.ref.origin = seq_.source;
    std::size_t next = 0, neutral = neutrals_.size();
    return RunBatch(options, [&] {
      while (next < seq_.frames.size() && !seq_.frames[next].has_face()) ++next;
      if (next == seq_.frames.size()) return false;
      current_ = next++;
      const SequenceFrame& f = seq_.frames[current_];
      const std::size_t n = neutral_of_.empty() ? 0 : neutral_of_[current_];
      if (n != neutral) s.neutral = neutrals_[neutral = n];
      ((s.ref.id = seq_.source) += " frame ") += std::to_string(f.frame);
      s.expressive.scheme = f.landmarks.scheme;
      s.expressive.points = f.landmarks.points;  // into the same storage
      s.expressive.source = f.landmarks.source;
      fn(s);
      return true;
    });
  }

 private:
  const Sequence& seq_;
  const std::vector<LandmarkSet>& neutrals_;
  const std::vector<std::size_t>& neutral_of_;
  std::size_t current_ = 0;
};

// Every frame with a face measured against its neutral through the one
// path of samples (SequenceSamples, FapSource::FromSamples) and classified;
// frames without a face fail with a reason.
Classified ClassifyFrames(const Sequence& seq, const std::vector<LandmarkSet>& neutrals, const std::vector<std::size_t>& neutral_of, const Classifier& c,
                          const MeasureOptions& measure) {
  const ColumnSelection columns(measure.faps, c.model().faps(), "the measurement");
  Classified out;
  const std::size_t T = seq.frames.size();
  out.values.resize(T);
  std::vector<std::string> errors(T);
  for (std::size_t k = 0; k < T; ++k) {
    if (!seq.frames[k].has_face()) errors[k] = "no face in the frame";
  }
  std::vector<std::size_t> at;
  auto samples = std::make_unique<SequenceSamples>(seq, neutrals, neutral_of);
  const SequenceSamples& frames = *samples;
  const std::unique_ptr<FapSource> rows = FapSource::FromSamples(std::move(samples), measure);
  BatchOptions batch;
  batch.on_error = [&](const InputError& e) { errors[frames.current()] = e.what(); };
  rows->ForEach(batch, [&](const FapRow& r) {
    out.values[frames.current()] = columns.Select(r.values);
    at.push_back(frames.current());
  });
  std::vector<ClassifierInput> inputs;
  for (std::size_t k : at) inputs.push_back({&out.values[k], Gender::kUnknown, Intensity::kUnknown});
  const RowPredictions p = ClassifyMany(c, inputs);
  out.predictions.Reset(T);
  for (std::size_t k = 0; k < T; ++k) out.predictions.SetError(k, errors[k]);
  for (std::size_t j = 0; j < at.size(); ++j) {
    if (p.ok(j)) {
      out.predictions.mutable_predictions()[at[j]] = p.prediction(j);
    } else {
      out.predictions.SetError(at[j], p.error(j));
    }
  }
  return out;
}

// The neutral(s) of a sequence by its spec (see the header), and the
// classifier of frames measured against them.
struct ChosenNeutral {
  Neutrals neutrals;
  const Classifier* classifier = nullptr;
  Reference reference = Reference::kOwnNeutral;
};

ChosenNeutral ChooseNeutral(const Sequence& seq, const std::vector<std::size_t>& faces, const Classifier* own, const Classifier* mean, const LandmarkSet& mean_face,
                         const TimelineOptions& options) {
  const NeutralSpec& spec = options.neutral;
  const bool incremental = options.lag >= 0;
  switch (spec.kind) {
    case NeutralSpec::Kind::kMean:
      return {FixedNeutral(mean_face), mean, Reference::kMeanNeutral};
    case NeutralSpec::Kind::kFile: {
      LandmarkSet face = ReadOneLandmarkSet(spec.file);
      if (face.size() != kNumIbugPoints) throw InputError(spec.file, "the neutral face must have the 68 landmarks");
      return {FixedNeutral(std::move(face)), own};
    }
    case NeutralSpec::Kind::kFirst: {
      const std::unique_ptr<NeutralEstimator> first = FirstFrames(faces, static_cast<std::size_t>(spec.first));
      return {EstimateNeutrals(seq, *first, incremental), own};
    }
    case NeutralSpec::Kind::kAuto: break;
  }
  const Classified against_mean = ClassifyFrames(seq, {mean_face}, {}, *mean, options.measure);
  std::vector<double> p_neutral(seq.frames.size(), std::nan(""));  // NaN: not measured
  bool any = false;
  for (std::size_t k : faces) {
    if (against_mean.predictions.ok(k)) {
      p_neutral[k] = against_mean.predictions.prediction(k).posterior[static_cast<std::size_t>(Emotion::kNeutral)];
      any = true;
    }
  }
  if (!any) throw InputError(seq.source, "no frame could be measured against the mean neutral face to find the neutral frames");
  const std::unique_ptr<NeutralEstimator> most = MostNeutralFrames(std::move(p_neutral));
  return {EstimateNeutrals(seq, *most, incremental), own};
}

// Frame k of the timeline from the sequence's frame and its prediction,
// then the filtered posteriors, label and intensity of every frame.
void FilterFrames(const Sequence& seq, const Classified& c, const Neutrals& n, const std::vector<bool>& used, const TimelineOptions& options, Timeline& t) {
  const std::vector<std::size_t>& neutral_of = n.of_frame;
  const std::vector<std::vector<std::size_t>>& made_of = n.made_of;
  const std::vector<Emotion> columns = PosteriorColumns(true);
  const auto T = static_cast<Eigen::Index>(seq.frames.size()), K = static_cast<Eigen::Index>(columns.size());
  Eigen::MatrixXd log_emission = Eigen::MatrixXd::Constant(T, K, std::nan(""));
  std::vector<double> times(seq.frames.size());
  t.frames.resize(seq.frames.size());
  for (Eigen::Index k = 0; k < T; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    const SequenceFrame& f = seq.frames[ku];
    TimelineFrame& out = t.frames[ku];
    out.frame = f.frame;
    out.time = f.time;
    out.status = f.status;
    out.fit = f.fit;
    out.neutral_used = used[ku];
    out.neutral_n = static_cast<int>(made_of[neutral_of.empty() ? 0 : neutral_of[ku]].size());
    times[ku] = f.time;
    if (!c.predictions.ok(ku)) {
      out.error = c.predictions.error(ku);
      continue;
    }
    const Prediction& p = c.predictions.prediction(ku);
    out.classified = true;
    out.faps = c.values[ku];
    out.raw = p.posterior;
    for (Eigen::Index j = 0; j < K; ++j) log_emission(k, j) = p.log_posterior[static_cast<std::size_t>(columns[static_cast<std::size_t>(j)])];
  }
  const Eigen::MatrixXd post =
      options.lag < 0 ? SmoothPosteriors(log_emission, times, options.filter) : FixedLagPosteriors(log_emission, times, options.filter, options.lag);
  for (Eigen::Index k = 0; k < T; ++k) {
    TimelineFrame& out = t.frames[static_cast<std::size_t>(k)];
    Eigen::Index best = 0;
    for (Eigen::Index j = 0; j < K; ++j) {
      out.filtered[static_cast<std::size_t>(columns[static_cast<std::size_t>(j)])] = post(k, j);
      if (post(k, j) > post(k, best)) best = j;
    }
    out.emotion = columns[static_cast<std::size_t>(best)];
    const bool same = out.classified && c.predictions.prediction(static_cast<std::size_t>(k)).emotion == out.emotion;
    out.intensity = out.emotion == Emotion::kNeutral ? Intensity::kNone
                    : same                          ? c.predictions.prediction(static_cast<std::size_t>(k)).intensity
                                                    : Intensity::kUnknown;
  }
}

}  // namespace

Timeline RunTimeline(const Sequence& seq, const Classifier* own, const Classifier* mean, const LandmarkSet& mean_face, const TimelineOptions& options) {
  Timeline t;
  t.source = seq.source;
  t.face_id = seq.face_id;
  std::vector<std::size_t> faces;
  for (std::size_t k = 0; k < seq.frames.size(); ++k) {
    if (seq.frames[k].has_face()) faces.push_back(k);
  }
  if (faces.empty()) throw InputError(seq.source, "no frame of face " + std::to_string(seq.face_id) + " has a face: there is nothing to measure");
  const NeutralSpec& spec = options.neutral;
  if (spec.kind != NeutralSpec::Kind::kMean && !own) throw std::invalid_argument("RunTimeline: an own-neutral classifier is needed");
  if ((spec.kind == NeutralSpec::Kind::kMean || spec.kind == NeutralSpec::Kind::kAuto) && !mean) {
    throw std::invalid_argument("RunTimeline: a mean-neutral classifier is needed");
  }
  const ChosenNeutral chosen = ChooseNeutral(seq, faces, own, mean, mean_face, options);
  const Neutrals& n = chosen.neutrals;
  t.reference = chosen.reference;
  const std::vector<std::vector<std::size_t>>& made_of = n.made_of;
  // Which frames the neutrals were made of: every frame used by any of them, in order.
  std::vector<bool> used(seq.frames.size(), false);
  for (const auto& m : made_of) {
    for (std::size_t k : m) used[k] = true;
  }
  for (std::size_t k = 0; k < used.size(); ++k) {
    if (used[k]) t.neutral_frames.push_back(seq.frames[k].frame);
  }
  const Classified c = ClassifyFrames(seq, n.faces, n.of_frame, *chosen.classifier, options.measure);
  FilterFrames(seq, c, n, used, options, t);
  t.events = FindEvents(t.frames);
  return t;
}

}  // namespace fapbayes

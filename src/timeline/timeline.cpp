#include "timeline/timeline.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <optional>

#include "core/error.hpp"
#include "core/text.hpp"
#include "landmarks/landmark_io.hpp"
#include "measure/fap_source.hpp"
#include "model/covariance.hpp"
#include "mpeg4/faps.hpp"
#include "mpeg4/ibug68.hpp"

namespace fapbayes {

NeutralSpec ParseNeutralSpec(const std::string& text) {
  NeutralSpec s;
  if (text == "auto") return s;
  if (text == "mean") {
    s.kind = NeutralSpec::Kind::kMean;
    return s;
  }
  if (text == "first") {
    s.kind = NeutralSpec::Kind::kFirst;
    return s;
  }
  if (text.rfind("first:", 0) == 0) {
    const std::string k = text.substr(6);
    int n = 0;
    std::size_t used = 0;
    try {
      n = std::stoi(k, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != k.size() || n < 1) throw UsageError("the neutral reference first:K needs a whole number K >= 1, found \"" + k + "\"");
    s.kind = NeutralSpec::Kind::kFirst;
    s.first = n;
    return s;
  }
  if (text.empty()) throw UsageError("the neutral reference: expected first, first:K, mean, auto or a landmark file, found nothing");
  s.kind = NeutralSpec::Kind::kFile;
  s.file = text;
  return s;
}

std::string ToString(const NeutralSpec& spec) {
  switch (spec.kind) {
    case NeutralSpec::Kind::kAuto: return "auto";
    case NeutralSpec::Kind::kMean: return "mean";
    case NeutralSpec::Kind::kFirst: return spec.first == 1 ? "first" : "first:" + std::to_string(spec.first);
    case NeutralSpec::Kind::kFile: return spec.file;
  }
  return "?";
}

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

namespace {

// At most this many faces make a median: more are sampled evenly (a median of
// 1001 of thousands of neutral frames is as good, and the selection is what
// costs).
constexpr std::size_t kMedianFaces = 1001;

// The per-point median of faces aligned (similarity, 68 points) onto the
// first (of at most kMedianFaces of them, evenly spaced: the first, the
// last and those between at equal steps).
LandmarkSet MedianAligned(const std::vector<const LandmarkSet*>& all, const std::string& source) {
  std::vector<const LandmarkSet*> faces = all;
  if (all.size() > kMedianFaces) {
    faces.resize(kMedianFaces);
    for (std::size_t i = 0; i < kMedianFaces; ++i) faces[i] = all[(i * (all.size() - 1) + (kMedianFaces - 1) / 2) / (kMedianFaces - 1)];
  }
  const Eigen::Matrix2Xd& target = faces.front()->points;
  const auto N = static_cast<Eigen::Index>(faces.size()), P = target.cols();
  // Frames down, coordinates across (x0 y0 x1 y1 ...): each coordinate's values over the frames contiguous.
  Eigen::MatrixXd coords(N, 2 * P);
  for (Eigen::Index k = 0; k < N; ++k) {
    const Eigen::Matrix2Xd& f = faces[static_cast<std::size_t>(k)]->points;
    const Similarity s = FitSimilarity(f, target);
    const Eigen::Matrix2Xd a = (s.linear * f).colwise() + s.translation;
    coords.row(k) = Eigen::Map<const Eigen::RowVectorXd>(a.data(), 2 * P);
  }
  LandmarkSet out;
  out.points.resize(2, P);
  out.source = source;
  const auto m = static_cast<std::ptrdiff_t>(N / 2);
  for (Eigen::Index j = 0; j < 2 * P; ++j) {
    double* v = coords.col(j).data();
    std::nth_element(v, v + m, v + N);
    const double upper = v[m];
    // an even count: the mean of the two middle values (the lower one is the largest of the lower half)
    out.points(j % 2, j / 2) = N % 2 ? upper : 0.5 * (*std::max_element(v, v + m) + upper);
  }
  return out;
}

// A stream's neutral is made of at most its last this many chosen frames.
constexpr std::size_t kStreamWindow = 256;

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

}  // namespace

std::vector<std::size_t> NeutralFrames(const std::vector<double>& p_neutral) {
  std::vector<std::pair<double, std::size_t>> scored;
  for (std::size_t k = 0; k < p_neutral.size(); ++k) {
    if (!std::isnan(p_neutral[k])) scored.push_back({p_neutral[k], k});
  }
  std::vector<std::size_t> chosen;
  for (const auto& [p, k] : scored) {
    if (p >= 0.5) chosen.push_back(k);
  }
  if (chosen.empty() && !scored.empty()) {
    std::sort(scored.begin(), scored.end(), [](const auto& a, const auto& b) { return a.first > b.first || (a.first == b.first && a.second < b.second); });
    const std::size_t n = std::max<std::size_t>(1, scored.size() / 10);
    for (std::size_t j = 0; j < n; ++j) chosen.push_back(scored[j].second);
    std::sort(chosen.begin(), chosen.end());
  }
  return chosen;
}

std::vector<TimelineEvent> FindEvents(const std::vector<TimelineFrame>& frames) {
  std::vector<TimelineEvent> events;
  for (std::size_t k = 0; k < frames.size();) {
    const Emotion e = frames[k].emotion;
    std::size_t end = k;
    while (end + 1 < frames.size() && frames[end + 1].emotion == e) ++end;
    if (e != Emotion::kNeutral) {
      // Apex: the frame of the largest FAP norm averaged over the 5 frames
      // around it (the expression's peak, with landmark noise averaged
      // out; the posteriors saturate near 1 over most of a run), or of the
      // highest filtered posterior when no frame of the run was measured.
      TimelineEvent ev{e, k, k, end, 0.0};
      const auto size = [&](std::size_t j) {
        return frames[j].classified ? frames[j].faps.array().isNaN().select(0.0, frames[j].faps.array()).matrix().norm() : -1.0;
      };
      double norm = -1;
      for (std::size_t j = k; j <= end; ++j) {
        double sum = 0;
        int n = 0;
        for (std::size_t i = j > k + 2 ? j - 2 : k; i <= std::min(end, j + 2); ++i) {
          if (size(i) >= 0) {
            sum += size(i);
            ++n;
          }
        }
        const double mean_size = n ? sum / n : -1.0;
        const double p = frames[j].filtered[static_cast<std::size_t>(e)];
        if (mean_size > norm || (norm < 0 && p > frames[ev.apex].filtered[static_cast<std::size_t>(e)])) {
          norm = std::max(norm, mean_size);
          ev.apex = j;
        }
      }
      ev.peak = frames[ev.apex].filtered[static_cast<std::size_t>(e)];
      events.push_back(ev);
    }
    k = end + 1;
  }
  return events;
}

// The neutral(s) of a sequence and the classifier to use against them
// (see the header): one for an offline sequence; for a stream (lag >= 0)
// with auto or first:K, one per re-estimate, each frame measured against
// the one made of frames up to it.
struct Neutrals {
  std::vector<LandmarkSet> faces{1};
  std::vector<std::size_t> of_frame;               // per frame, into faces (empty: all the first)
  std::vector<std::vector<std::size_t>> made_of{1};  // per neutral, the frame indices it was made of
  const Classifier* classifier = nullptr;
  Reference reference = Reference::kOwnNeutral;
};

Neutrals EstimateNeutrals(const Sequence& seq, const std::vector<std::size_t>& faces, const Classifier* own, const Classifier* mean,
                          const LandmarkSet& mean_face, const TimelineOptions& options) {
  const NeutralSpec& spec = options.neutral;
  Neutrals n;
  n.classifier = own;
  std::vector<LandmarkSet>& neutrals = n.faces;
  std::vector<std::size_t>& neutral_of = n.of_frame;
  std::vector<std::vector<std::size_t>>& made_of = n.made_of;
  const bool stream = options.lag >= 0;
  const auto median_of = [&](const std::vector<std::size_t>& chosen) {
    std::vector<const LandmarkSet*> sets;
    for (std::size_t k : chosen) sets.push_back(&seq.frames[k].landmarks);
    return MedianAligned(sets, seq.source + " (neutral)");
  };
  // A stream's estimates: `chosen_at(j)` is the chosen set once faces[j] has
  // arrived (it grows, or its one frame changes). A new estimate is made
  // when the set has changed and has at most 16 frames, or has grown by an
  // eighth of the last estimate's frames since it; each from the set's last
  // kStreamWindow frames.
  const auto estimates = [&](const std::function<std::vector<std::size_t>(std::size_t)>& chosen_at) {
    neutrals.clear();
    made_of.clear();
    neutral_of.assign(seq.frames.size(), 0);
    std::size_t last_size = 0, last_back = 0, size_at_estimate = 0;
    for (std::size_t j = 0; j < faces.size(); ++j) {
      const std::vector<std::size_t> chosen = chosen_at(j);
      const bool changed = chosen.size() != last_size || chosen.back() != last_back;
      last_size = chosen.size();
      last_back = chosen.back();
      const std::size_t grown = chosen.size() - std::min(chosen.size(), size_at_estimate);
      if (neutrals.empty() || (changed && (chosen.size() <= 16 || 8 * grown >= std::min(chosen.size(), kStreamWindow)))) {
        std::vector<std::size_t> window(chosen.end() - static_cast<std::ptrdiff_t>(std::min(chosen.size(), kStreamWindow)), chosen.end());
        neutrals.push_back(median_of(window));
        made_of.push_back(std::move(window));
        size_at_estimate = chosen.size();
      }
      // this face's frame and the faceless frames after it, up to the next face
      const std::size_t end = j + 1 < faces.size() ? faces[j + 1] : seq.frames.size();
      for (std::size_t k = faces[j]; k < end; ++k) neutral_of[k] = neutrals.size() - 1;
    }
  };
  switch (spec.kind) {
    case NeutralSpec::Kind::kMean:
      neutrals[0] = mean_face;
      made_of[0].clear();
      n.classifier = mean;
      n.reference = Reference::kMeanNeutral;
      break;
    case NeutralSpec::Kind::kFile:
      neutrals[0] = ReadOneLandmarkSet(spec.file);
      if (neutrals[0].size() != kNumIbugPoints) throw InputError(spec.file, "the neutral face must have the 68 landmarks");
      break;
    case NeutralSpec::Kind::kFirst: {
      const std::size_t n = std::min<std::size_t>(faces.size(), static_cast<std::size_t>(spec.first));
      if (stream && n > 1) {  // the first frames have only themselves so far
        estimates([&](std::size_t j) { return std::vector<std::size_t>(faces.begin(), faces.begin() + static_cast<std::ptrdiff_t>(std::min(j + 1, n))); });
      } else {
        made_of[0].assign(faces.begin(), faces.begin() + static_cast<std::ptrdiff_t>(n));
        neutrals[0] = median_of(made_of[0]);
      }
      break;
    }
    case NeutralSpec::Kind::kAuto: {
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
      if (stream) {
        // As frames arrive: the frames so far at least 0.5 neutral, else the most neutral so far (the earliest of equals).
        std::vector<std::size_t> likely;
        std::optional<std::size_t> best;
        std::size_t taken = 0;
        estimates([&](std::size_t j) {
          for (; taken <= j; ++taken) {
            const std::size_t k = faces[taken];
            if (std::isnan(p_neutral[k])) continue;
            if (p_neutral[k] >= 0.5) likely.push_back(k);
            if (!best || p_neutral[k] > p_neutral[*best]) best = k;
          }
          if (!likely.empty()) return likely;
          return best ? std::vector<std::size_t>{*best} : std::vector<std::size_t>{faces.front()};
        });
        break;
      }
      const std::vector<std::size_t> chosen = NeutralFrames(p_neutral);
      made_of[0] = chosen;
      neutrals[0] = median_of(chosen);
      break;
    }
  }
  return n;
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
  const Neutrals n = EstimateNeutrals(seq, faces, own, mean, mean_face, options);
  t.reference = n.reference;
  const std::vector<std::vector<std::size_t>>& made_of = n.made_of;
  // Which frames the neutrals were made of: every frame used by any of them, in order.
  std::vector<bool> used(seq.frames.size(), false);
  for (const auto& m : made_of) {
    for (std::size_t k : m) used[k] = true;
  }
  for (std::size_t k = 0; k < used.size(); ++k) {
    if (used[k]) t.neutral_frames.push_back(seq.frames[k].frame);
  }
  const Classified c = ClassifyFrames(seq, n.faces, n.of_frame, *n.classifier, options.measure);
  FilterFrames(seq, c, n, used, options, t);
  t.events = FindEvents(t.frames);
  return t;
}

namespace {
// One escaping for every writer (core/text): CSV fields quoted where they need it, JSON strings escaped.
std::string JsonString(const std::string& s) { return "\"" + JsonEscape(s) + "\""; }
}  // namespace

void WriteTimelineHeader(std::ostream& out, TimelineFormat format, const std::vector<int>* faps) {
  if (format != TimelineFormat::kCsv) return;
  out << "source,face_id,frame,time,status,fit,neutral_used,neutral_n,emotion,intensity";
  for (Emotion e : PosteriorColumns(true)) out << ",p_" << Name(e);
  for (Emotion e : PosteriorColumns(true)) out << ",raw_" << Name(e);
  if (faps) {
    for (int f : *faps) out << ',' << FapColumnName(f);
  }
  out << '\n';
}

void WriteTimeline(std::ostream& out, const Timeline& t, TimelineFormat format, const std::vector<int>* faps) {
  const std::vector<Emotion> columns = PosteriorColumns(true);
  const std::string prefix = CsvField(t.source) + ',' + std::to_string(t.face_id) + ',';
  std::string line;  // each CSV row built here and written whole (a stream's per-field calls cost more than the numbers)
  for (const TimelineFrame& f : t.frames) {
    if (format == TimelineFormat::kCsv) {
      line = prefix;
      line += std::to_string(f.frame);
      line += ',';
      AppendNumber(line, f.time);
      ((line += ',') += Name(f.status)) += ',';
      if (std::isfinite(f.fit)) AppendNumber(line, f.fit);
      line += f.neutral_used ? ",1," : ",0,";
      line += std::to_string(f.neutral_n);
      ((line += ',') += Name(f.emotion)) += ',';
      line += Name(f.intensity);
      for (Emotion e : columns) {
        line += ',';
        AppendNumber(line, f.filtered[static_cast<std::size_t>(e)]);
      }
      for (Emotion e : columns) {
        line += ',';
        if (f.classified) AppendNumber(line, f.raw[static_cast<std::size_t>(e)]);
      }
      if (faps) {
        for (std::size_t j = 0; j < faps->size(); ++j) {
          line += ',';
          if (f.classified && std::isfinite(f.faps[static_cast<Eigen::Index>(j)])) AppendNumber(line, f.faps[static_cast<Eigen::Index>(j)]);
        }
      }
      line += '\n';
      out.write(line.data(), static_cast<std::streamsize>(line.size()));
      continue;
    }
    out << "{\"source\":" << JsonString(t.source) << ",\"face_id\":" << t.face_id << ",\"frame\":" << f.frame << ",\"time\":" << FormatNumber(f.time)
        << ",\"status\":\"" << Name(f.status) << "\",\"fit\":" << (std::isfinite(f.fit) ? FormatNumber(f.fit) : "null")
        << ",\"neutral_used\":" << (f.neutral_used ? "true" : "false") << ",\"neutral_n\":" << f.neutral_n << ",\"emotion\":\""
        << Name(f.emotion) << "\",\"intensity\":\"" << Name(f.intensity) << "\",\"posteriors\":{";
    for (std::size_t j = 0; j < columns.size(); ++j) out << (j ? "," : "") << '"' << Name(columns[j]) << "\":" << FormatNumber(f.filtered[static_cast<std::size_t>(columns[j])]);
    out << "},\"raw\":";
    if (!f.classified) {
      out << "null";
    } else {
      out << '{';
      for (std::size_t j = 0; j < columns.size(); ++j) out << (j ? "," : "") << '"' << Name(columns[j]) << "\":" << FormatNumber(f.raw[static_cast<std::size_t>(columns[j])]);
      out << '}';
    }
    if (!f.error.empty()) out << ",\"error\":" << JsonString(f.error);
    if (faps && f.classified) {
      out << ",\"faps\":{";
      for (std::size_t j = 0; j < faps->size(); ++j) {
        const double v = f.faps[static_cast<Eigen::Index>(j)];
        out << (j ? "," : "") << '"' << FapColumnName((*faps)[j]) << "\":" << (std::isfinite(v) ? FormatNumber(v) : "null");
      }
      out << '}';
    }
    out << "}\n";
  }
}

void WriteEventsHeader(std::ostream& out, TimelineFormat format) {
  if (format == TimelineFormat::kCsv) out << "source,face_id,emotion,onset,apex,offset,onset_frame,apex_frame,offset_frame,peak\n";
}

void WriteEvents(std::ostream& out, const Timeline& t, TimelineFormat format) {
  for (const TimelineEvent& e : t.events) {
    const TimelineFrame &a = t.frames[e.onset], &b = t.frames[e.apex], &c = t.frames[e.offset];
    if (format == TimelineFormat::kJsonl) {
      out << "{\"source\":" << JsonString(t.source) << ",\"face_id\":" << t.face_id << ",\"emotion\":\"" << Name(e.emotion) << "\",\"onset\":" << FormatNumber(a.time)
          << ",\"apex\":" << FormatNumber(b.time) << ",\"offset\":" << FormatNumber(c.time) << ",\"onset_frame\":" << a.frame << ",\"apex_frame\":" << b.frame
          << ",\"offset_frame\":" << c.frame << ",\"peak\":" << FormatNumber(e.peak) << "}\n";
      continue;
    }
    out << CsvField(t.source) << ',' << t.face_id << ',' << Name(e.emotion) << ',' << FormatNumber(a.time) << ',' << FormatNumber(b.time) << ','
        << FormatNumber(c.time) << ',' << a.frame << ',' << b.frame << ',' << c.frame << ',' << FormatNumber(e.peak) << '\n';
  }
}

}  // namespace fapbayes

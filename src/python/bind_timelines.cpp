// fapbayes._fapbayes, timelines: Per-frame timelines of landmark sequences.
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "convert.hpp"
#include "core/error.hpp"
#include "measure/neutral_face.hpp"
#include "model/model_io.hpp"
#include "mpeg4/faps.hpp"
#include "mpeg4/ibug68.hpp"
#include "timeline/sequence.hpp"
#include "timeline/timeline.hpp"

namespace fapbayes::python {

using namespace pybind11::literals;

namespace {

// (frames, 68, 2) landmarks (a frame all NaN: no face) and their times
// (None: frame / fps) as a sequence; ValueError for anything else.
Sequence SequenceFromArrays(py::handle landmarks, py::handle times, double fps, const std::string& source) {
  const py::array_t<double> a = AsDoubles(landmarks, "landmarks");
  if (a.ndim() != 3 || a.shape(1) != kNumIbugPoints || a.shape(2) != 2) {
    ValueError("landmarks: expected a sequence of shape (frames, 68, 2) (a frame of NaN: no face), found shape " + ShapeText(a));
  }
  const auto T = static_cast<std::size_t>(a.shape(0));
  std::vector<double> t(T);
  if (times.is_none()) {
    if (!(fps > 0)) ValueError("fps: expected a frame rate > 0, found " + std::to_string(fps));
    for (std::size_t k = 0; k < T; ++k) t[k] = static_cast<double>(k) / fps;
  } else {
    const py::array_t<double> ta = AsDoubles(times, "times");
    if (ta.ndim() != 1 || static_cast<std::size_t>(ta.shape(0)) != T) ValueError("times: expected one time per frame (" + std::to_string(T) + "), found shape " + ShapeText(ta));
    for (std::size_t k = 0; k < T; ++k) {
      t[k] = ta.at(static_cast<py::ssize_t>(k));
      if (!std::isfinite(t[k]) || (k > 0 && t[k] < t[k - 1])) ValueError("times[" + std::to_string(k) + "]: expected finite times that never decrease");
    }
  }
  Sequence seq;
  seq.source = source;
  seq.timestamps = !times.is_none();
  const double* d = a.data();
  for (std::size_t k = 0; k < T; ++k) {
    SequenceFrame f;
    f.frame = static_cast<long>(k) + 1;
    f.time = t[k];
    f.fit = std::nan("");
    const double* frame = d + k * kNumIbugPoints * 2;
    bool any_nan = false, all_nan = true;
    for (int j = 0; j < kNumIbugPoints * 2; ++j) {
      any_nan = any_nan || std::isnan(frame[j]);
      all_nan = all_nan && std::isnan(frame[j]);
    }
    if (all_nan) {
      f.status = FrameStatus::kMissing;
    } else {
      if (any_nan) ValueError("landmarks[" + std::to_string(k) + "]: some points are NaN: a frame is all NaN (no face) or all finite");
      f.landmarks.points.resize(2, kNumIbugPoints);
      for (int j = 0; j < kNumIbugPoints; ++j) {
        f.landmarks.points(0, j) = frame[2 * j];
        f.landmarks.points(1, j) = frame[2 * j + 1];
        if (std::isinf(frame[2 * j]) || std::isinf(frame[2 * j + 1])) ValueError("landmarks[" + std::to_string(k) + "]: a point is infinite");
      }
      f.landmarks.source = source + " frame " + std::to_string(k + 1);
    }
    seq.frames.push_back(std::move(f));
  }
  return seq;
}

// A timeline as arrays: per frame time, filtered emotion and intensity
// codes, posteriors (filtered and raw, in PosteriorColumns order), FAPs
// (num_faps columns), status, neutral use; the events and errors as lists.
py::dict TimelineDict(const Timeline& tl, std::size_t num_faps) {
  const std::vector<Emotion> columns = PosteriorColumns(true);
  const auto K = static_cast<py::ssize_t>(columns.size()), n = static_cast<py::ssize_t>(tl.frames.size()), F = static_cast<py::ssize_t>(num_faps);
  py::array_t<double> filtered({n, K}), raw({n, K}), faps({n, F}), time(n);
  py::array_t<std::int8_t> emotion(n), intensity(n);
  py::array_t<bool> neutral_used(n);
  py::array_t<int> neutral_n(n);
  py::list status, errors;
  for (py::ssize_t k = 0; k < n; ++k) {
    const TimelineFrame& f = tl.frames[static_cast<std::size_t>(k)];
    time.mutable_data()[k] = f.time;
    neutral_used.mutable_data()[k] = f.neutral_used;
    neutral_n.mutable_data()[k] = f.neutral_n;
    emotion.mutable_data()[k] = static_cast<std::int8_t>(f.emotion);
    intensity.mutable_data()[k] = static_cast<std::int8_t>(f.intensity);
    status.append(std::string(Name(f.status)));
    if (!f.error.empty()) errors.append(py::make_tuple(k, f.error));
    for (py::ssize_t c = 0; c < K; ++c) {
      const auto e = static_cast<std::size_t>(columns[static_cast<std::size_t>(c)]);
      filtered.mutable_data()[k * K + c] = f.filtered[e];
      raw.mutable_data()[k * K + c] = f.classified ? f.raw[e] : std::nan("");
    }
    for (py::ssize_t j = 0; j < F; ++j) faps.mutable_data()[k * F + j] = f.classified ? f.faps[j] : std::nan("");
  }
  py::list events;
  for (const TimelineEvent& e : tl.events) {
    py::dict ev;
    ev["emotion"] = std::string(Name(e.emotion));
    ev["onset"] = tl.frames[e.onset].time;
    ev["apex"] = tl.frames[e.apex].time;
    ev["offset"] = tl.frames[e.offset].time;
    ev["onset_frame"] = tl.frames[e.onset].frame;
    ev["apex_frame"] = tl.frames[e.apex].frame;
    ev["offset_frame"] = tl.frames[e.offset].frame;
    ev["peak"] = e.peak;
    events.append(ev);
  }
  return py::dict("time"_a = time, "emotion"_a = emotion, "intensity"_a = intensity, "posterior"_a = filtered, "raw"_a = raw, "faps"_a = faps,
                  "status"_a = status, "errors"_a = errors, "events"_a = events, "columns"_a = Names(columns), "neutral_frames"_a = tl.neutral_frames,
                  "neutral_used"_a = neutral_used, "neutral_n"_a = neutral_n, "reference"_a = std::string(Name(tl.reference)));
}

}  // namespace

void BindTimelines(py::module_& m) {
  m.def(
      "timeline",
      [](py::handle landmarks, py::handle times, double fps, const std::string& neutral, double stay, int lag, py::object own_model, py::object mean_model,
         const std::string& measurement, const std::string& mean_face, const std::string& source) {
        const Sequence seq = SequenceFromArrays(landmarks, times, fps, source);
        TimelineOptions o;
        o.neutral = ParseNeutralSpec(neutral);
        if (!(stay > 0 && stay < 1)) ValueError("stay: expected a probability in (0, 1), found " + std::to_string(stay));
        o.filter.stay = stay;
        if (lag < -1) ValueError("lag: expected -1 (offline) or a number of frames >= 0");
        o.lag = lag;
        o.measure = MeasurementFrom(measurement);
        Timeline tl;
        {
          const Model* own_m = own_model.is_none() ? nullptr : own_model.cast<const Model*>();
          const Model* mean_m = mean_model.is_none() ? nullptr : mean_model.cast<const Model*>();
          py::gil_scoped_release release;
          const TimelineClassifiers models =
              MakeTimelineClassifiers(o.neutral, {[&] { return own_m ? *own_m : ReadModel(DefaultModelPath()); }, "model"},
                                      {[&] { return mean_m ? *mean_m : ReadModel(DefaultMeanNeutralModelPath()); }, "mean_model"}, mean_face, {});
          tl = RunTimeline(seq, models.own.get(), models.mean.get(), models.mean_face, o);
        }
        return TimelineDict(tl, o.measure.faps.size());
      },
      py::arg("landmarks"), py::arg("times") = py::none(), py::arg("fps") = 25.0, py::arg("neutral") = "auto", py::arg("stay") = 0.5, py::arg("lag") = -1,
      py::arg("model") = py::none(), py::arg("mean_model") = py::none(), py::arg("measurement") = "ckplus-reference", py::arg("mean_face") = "",
      py::arg("source") = "arrays");
}

}  // namespace fapbayes::python

// Conversions between numpy arrays / Python labels and the library's types,
// shared by the binding files of the module (bind_*.cpp). Landmarks in
// pixels (x right, y down), arrays (68, 2) or (n, 68, 2); FAPs in FAPU, one
// column per FAP. A wrong shape or label is a ValueError naming the argument.
#include "convert.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>

#include "core/error.hpp"
#include "core/parallel.hpp"
#include "mpeg4/faps.hpp"
#include "mpeg4/ibug68.hpp"

namespace fapbayes::python {

std::string ShapeText(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t d = 0; d < a.ndim(); ++d) s += (d ? ", " : "") + std::to_string(a.shape(d));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

// obj as a float64 array; numbers of other types are converted (a copy), float64 arrays are not copied.
py::array_t<double> AsDoubles(py::handle obj, const std::string& what) {
  if (obj.is_none()) ValueError(what + ": expected an array, found None");
  py::array_t<double> a = py::array_t<double, py::array::forcecast>::ensure(obj);
  if (!a) {
    PyErr_Clear();
    ValueError(what + ": expected an array of numbers, found " + std::string(py::str(py::type::handle_of(obj).attr("__name__"))));
  }
  return a;
}

Samples AsSamples(py::handle obj, const std::string& what, Eigen::Index want_cols) {
  Samples s;
  s.array = AsDoubles(obj, what);
  if (s.array.ndim() != 2) {
    ValueError(what + ": expected a 2-D array (samples x " + std::to_string(want_cols) + " FAPs), found shape " + ShapeText(s.array));
  }
  if (s.array.shape(1) != want_cols) {
    ValueError(what + ": expected " + std::to_string(want_cols) + " columns (one per model FAP), found " + std::to_string(s.array.shape(1)));
  }
  const auto whole = [](py::ssize_t stride) { return stride >= 0 && stride % static_cast<py::ssize_t>(sizeof(double)) == 0; };
  if (!whole(s.array.strides(0)) || !whole(s.array.strides(1))) {
    s.array = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(s.array);
  }
  s.data = s.array.data();
  s.rows = s.array.shape(0);
  s.cols = s.array.shape(1);
  s.row_step = std::max<Eigen::Index>(1, s.array.strides(0) / static_cast<py::ssize_t>(sizeof(double)));
  s.col_step = std::max<Eigen::Index>(1, s.array.strides(1) / static_cast<py::ssize_t>(sizeof(double)));
  return s;
}

// (68, 2) or (n, 68, 2) -> n 68-point sets; finite values only.
std::vector<LandmarkSet> SetsFromArray(py::handle obj, const std::string& what) {
  const py::array_t<double> a = AsDoubles(obj, what);
  const bool single = a.ndim() == 2;
  if (!((single && a.shape(0) == kNumIbugPoints && a.shape(1) == 2) || (a.ndim() == 3 && a.shape(1) == kNumIbugPoints && a.shape(2) == 2))) {
    ValueError(what + ": expected landmarks of shape (68, 2) or (n, 68, 2) (x right, y down, pixels), found shape " + ShapeText(a));
  }
  const py::ssize_t n = single ? 1 : a.shape(0);
  std::vector<LandmarkSet> sets(static_cast<std::size_t>(n));
  const auto at = [&](py::ssize_t k, py::ssize_t p, py::ssize_t c) {
    const char* base = reinterpret_cast<const char*>(a.data());
    const py::ssize_t offset = single ? p * a.strides(0) + c * a.strides(1) : k * a.strides(0) + p * a.strides(1) + c * a.strides(2);
    return *reinterpret_cast<const double*>(base + offset);
  };
  for (py::ssize_t k = 0; k < n; ++k) {
    LandmarkSet& set = sets[static_cast<std::size_t>(k)];
    set.points.resize(2, kNumIbugPoints);
    set.source = single ? what : what + "[" + std::to_string(k) + "]";
    for (py::ssize_t p = 0; p < kNumIbugPoints; ++p) {
      for (py::ssize_t c = 0; c < 2; ++c) {
        const double v = at(k, p, c);
        if (!std::isfinite(v)) ValueError(set.source + ": point " + std::to_string(p) + " has " + (c ? "y" : "x") + " = " + std::to_string(v) + ", expected a finite number");
        set.points(c, p) = v;
      }
    }
  }
  return sets;
}

// n 68-point sets -> (n, 68, 2); sets without points (no neutral frame) are NaN.
py::array_t<double> ArrayFromSets(const std::vector<const LandmarkSet*>& sets) {
  py::array_t<double> out({static_cast<py::ssize_t>(sets.size()), static_cast<py::ssize_t>(kNumIbugPoints), py::ssize_t{2}});
  double* d = out.mutable_data();
  for (std::size_t k = 0; k < sets.size(); ++k) {
    for (int p = 0; p < kNumIbugPoints; ++p) {
      for (int c = 0; c < 2; ++c) {
        const bool has = sets[k]->size() == kNumIbugPoints;
        d[(k * kNumIbugPoints + static_cast<std::size_t>(p)) * 2 + static_cast<std::size_t>(c)] = has ? sets[k]->points(c, p) : std::nan("");
      }
    }
  }
  return out;
}

void Require68(const LandmarkSet& set, const std::string& where) {
  if (set.scheme != LandmarkScheme::kIbug68 || set.size() != kNumIbugPoints) {
    throw InputError(where, "holds " + std::to_string(set.size()) + " MPEG-4 feature points, not the 68 points that arrays of shape (68, 2) hold");
  }
}

std::optional<Emotion> ParseEmotionLabel(std::string_view t) { return ParseEmotion(t); }
std::optional<Gender> ParseGenderLabel(std::string_view t) { return ParseGender(t); }
std::optional<Intensity> ParseIntensityLabel(std::string_view t) { return ParseIntensity(t); }

CellKey CellKeyFrom(const std::string& emotion, const std::string& gender, const std::string& intensity) {
  const std::optional<Emotion> e = ParseEmotion(emotion);
  const std::optional<CellGender> g = ParseCellGender(gender);
  const std::optional<Intensity> i = ParseIntensity(intensity);
  if (!e) ValueError("emotion: expected one of " + EmotionNameList() + ", found '" + emotion + "'");
  if (!g) ValueError("gender: expected female, male or mixt (a cell's gender), found '" + gender + "'");
  if (!i) ValueError("intensity: expected mild, strong or none, found '" + intensity + "'");
  return {*e, *g, *i};
}

Reference ReferenceFrom(const std::string& text) {
  const std::optional<Reference> r = ParseReference(text);
  if (!r) ValueError("reference: expected own-neutral or mean-neutral, found '" + text + "'");
  return *r;
}

MeasureOptions MeasurementFrom(const std::string& name) {
  try {
    return MeasureOptionsByName(name);
  } catch (const UsageError& e) {
    ValueError(std::string("measurement: ") + e.what());
  }
}

py::list Names(const std::vector<Emotion>& emotions) {
  py::list out;
  for (Emotion e : emotions) out.append(std::string(Name(e)));
  return out;
}

py::list FapNames(const std::vector<int>& faps) {
  py::list out;
  for (int f : faps) out.append(FapColumnName(f));
  return out;
}

PredictionArrays::PredictionArrays(py::ssize_t n, std::vector<Emotion> columns)
    : columns_(std::move(columns)), emotion_(n), intensity_(n), posterior_({n, static_cast<py::ssize_t>(columns_.size())}),
      log_posterior_({n, static_cast<py::ssize_t>(columns_.size())}), e_(emotion_.mutable_data()), i_(intensity_.mutable_data()),
      post_(posterior_.mutable_data()), logp_(log_posterior_.mutable_data()) {}

void PredictionArrays::Set(py::ssize_t row, const Prediction& p) {
  const auto K = static_cast<py::ssize_t>(columns_.size());
  e_[row] = static_cast<std::int8_t>(p.emotion);
  i_[row] = static_cast<std::int8_t>(p.intensity);
  for (py::ssize_t c = 0; c < K; ++c) {
    const auto slot = static_cast<std::size_t>(columns_[static_cast<std::size_t>(c)]);
    post_[row * K + c] = p.posterior[slot];
    logp_[row * K + c] = p.log_posterior[slot];
  }
}

void PredictionArrays::SetFailed(py::ssize_t row) {
  const auto K = static_cast<py::ssize_t>(columns_.size());
  e_[row] = -1;
  i_[row] = -1;
  std::fill(post_ + row * K, post_ + (row + 1) * K, std::nan(""));
  std::fill(logp_ + row * K, logp_ + (row + 1) * K, std::nan(""));
}

py::dict PredictionArrays::Finish(py::list errors) {
  py::dict out;
  out["emotion"] = emotion_;
  out["intensity"] = intensity_;
  out["posterior"] = posterior_;
  out["log_posterior"] = log_posterior_;
  out["columns"] = Names(columns_);
  out["errors"] = std::move(errors);
  return out;
}

py::dict PredictionsDict(const RowPredictions& p, const std::vector<Emotion>& columns) {
  PredictionArrays arrays(static_cast<py::ssize_t>(p.size()), columns);
  {
    py::gil_scoped_release release;
    for (std::size_t k = 0; k < p.size(); ++k) {
      if (p.ok(k)) {
        arrays.Set(static_cast<py::ssize_t>(k), p.prediction(k));
      } else {
        arrays.SetFailed(static_cast<py::ssize_t>(k));
      }
    }
  }
  py::list errors;
  for (std::size_t k = 0; k < p.size(); ++k) {
    if (!p.ok(k)) errors.append(py::make_tuple(k, p.error(k)));
  }
  return arrays.Finish(std::move(errors));
}

std::vector<Emotion> ColumnsFrom(py::handle obj, const Classifier& c) {
  if (obj.is_none()) {
    const bool with_neutral = std::find(c.classes().begin(), c.classes().end(), Emotion::kNeutral) != c.classes().end();
    return PosteriorColumns(with_neutral);
  }
  std::vector<Emotion> out;
  for (py::handle item : obj) {
    const std::string name = py::str(item);
    const std::optional<Emotion> e = ParseEmotion(name);
    if (!e) ValueError("columns: '" + name + "' is not an emotion (" + EmotionNameList() + ")");
    out.push_back(*e);
  }
  return out;
}

PyClassifier MakePyClassifier(const Model& model, const std::string& covariance, const std::string& priors, double var_smoothing,
                              const std::string& variance, double rda_alpha) {
  ClassifierOptions o;
  try {
    o = ParseClassifierOptions(covariance, priors, var_smoothing, variance, rda_alpha);
  } catch (const SettingError& e) {
    ValueError(e.setting + ": " + e.what());
  }
  return {std::shared_ptr<const Classifier>(MakeClassifier(model, o, "the model")), covariance, priors, var_smoothing, variance, rda_alpha};
}

// Labels per row (or one for every row): samples grouped by gender and
// intensity (ClassifyMany), each row's failure kept.
RowPredictions ClassifyArray(const Classifier& c, const Samples& X, py::handle gender, py::handle intensity) {
  const auto n = static_cast<std::size_t>(X.rows);
  const std::vector<Gender> g = Labels<Gender>(gender, n, "gender", Gender::kUnknown, ParseGenderLabel, "female, male or unknown");
  const std::vector<Intensity> i = Labels<Intensity>(intensity, n, "intensity", Intensity::kUnknown, ParseIntensityLabel, "mild, strong, none or unknown");
  py::gil_scoped_release release;
  std::vector<Eigen::VectorXd> rows(n);
  std::vector<ClassifierInput> inputs(n);
  const ConstMap m = X.Map();
  for (std::size_t k = 0; k < n; ++k) {
    rows[k] = m.row(static_cast<Eigen::Index>(k)).transpose();
    inputs[k] = {&rows[k], g[k], i[k]};
  }
  return ClassifyMany(c, inputs);
}

// One gender and intensity for every row: the batch entry point on chunks
// of rows (on every core), each chunk's predictions written straight into
// the arrays while they are in cache.
py::dict ClassifyUniform(const Classifier& c, const Samples& X, Gender gender, Intensity intensity, const std::vector<Emotion>& columns) {
  PredictionArrays arrays(static_cast<py::ssize_t>(X.rows), columns);
  {
    py::gil_scoped_release release;
    ForEachChunk(X.Map(), 4096, [&](Eigen::Index r0, const auto& block) {
      thread_local std::vector<Prediction> buffer;
      c.ClassifyBatch(block, gender, intensity, buffer);
      for (Eigen::Index r = 0; r < block.rows(); ++r) arrays.Set(r0 + r, buffer[static_cast<std::size_t>(r)]);
    });
  }
  return arrays.Finish(py::list());
}

// labels[codes] for a 1-D array `labels` indexed by emotion code (any
// dtype), as numpy's take without its per-element dispatch and reference
// counting: the labels of a batch of predictions.
py::array LabelsOfCodes(const py::array_t<std::int8_t>& codes, py::handle labels_obj) {
  const py::array labels = py::array::ensure(labels_obj);
  if (!labels || labels.ndim() != 1 || labels.shape(0) < kNumEmotions) throw py::value_error("labels: a 1-D array of at least one label per emotion code");
  const py::ssize_t n = codes.shape(0), size = labels.itemsize(), step = labels.strides(0);
  const std::int8_t* c = codes.data();
  std::array<py::ssize_t, kNumEmotions> uses{};
  for (py::ssize_t k = 0; k < n; ++k) {
    if (c[k] < 0 || c[k] >= kNumEmotions) throw py::value_error("labels: no label for emotion code " + std::to_string(c[k]));
    ++uses[static_cast<std::size_t>(c[k])];
  }
  py::array out(labels.dtype(), std::vector<py::ssize_t>{n});  // object arrays come zeroed (NULL), nothing to release
  const auto* from = static_cast<const char*>(labels.data());
  auto* to = static_cast<char*>(out.mutable_data());
  if (labels.dtype().kind() == 'O') {  // references: each label's count raised once by its number of uses
    PyObject* label[kNumEmotions] = {};
    for (py::ssize_t l = 0; l < kNumEmotions; ++l) {
      label[l] = *reinterpret_cast<PyObject* const*>(from + l * step);
      Py_SET_REFCNT(label[l], Py_REFCNT(label[l]) + uses[static_cast<std::size_t>(l)]);
    }
    auto** dst = reinterpret_cast<PyObject**>(to);
    for (py::ssize_t k = 0; k < n; ++k) dst[k] = label[c[k]];
  } else {
    for (py::ssize_t k = 0; k < n; ++k) std::memcpy(to + k * size, from + c[k] * step, static_cast<std::size_t>(size));
  }
  return out;
}

bool UniformLabels(py::handle gender, py::handle intensity) {
  return (gender.is_none() || py::isinstance<py::str>(gender)) && (intensity.is_none() || py::isinstance<py::str>(intensity));
}

Gender OneGender(py::handle gender) { return Labels<Gender>(gender, 1, "gender", Gender::kUnknown, ParseGenderLabel, "female, male or unknown")[0]; }
Intensity OneIntensity(py::handle intensity) {
  return Labels<Intensity>(intensity, 1, "intensity", Intensity::kUnknown, ParseIntensityLabel, "mild, strong, none or unknown")[0];
}

py::dict DatasetArrays(const std::vector<SampleRef>& refs, const std::vector<const LandmarkSet*>& neutral, const std::vector<const LandmarkSet*>& expressive) {
  py::dict out;
  py::list id, subject, emotion, intensity, gender;
  for (const SampleRef& r : refs) {
    id.append(r.id);
    subject.append(r.subject);
    emotion.append(r.emotion ? std::string(Name(*r.emotion)) : std::string("unknown"));
    intensity.append(std::string(Name(r.intensity)));
    gender.append(std::string(Name(r.gender)));
  }
  out["id"] = id;
  out["subject"] = subject;
  out["emotion"] = emotion;
  out["intensity"] = intensity;
  out["gender"] = gender;
  out["neutral"] = ArrayFromSets(neutral);
  out["expressive"] = ArrayFromSets(expressive);
  return out;
}

py::list Errors(const std::vector<std::string>& errors) {
  py::list out;
  for (const std::string& e : errors) out.append(e);
  return out;
}

}  // namespace fapbayes::python

// fapbayes._fapbayes: the library behind Python (pybind11). Thin wrappers
// only: every function here converts numpy arrays and Python labels to the
// library's types, calls the library, and converts back; the package
// (src/python/fapbayes/__init__.py) names the results and holds the
// scikit-learn estimator.
//
// Conventions, as the library's: landmarks in pixels, image x right, y
// down, arrays of shape (68, 2) or (n, 68, 2) in iBUG order; FAPs in FAPU,
// one column per FAP (NaN = unavailable). Errors: the library's InputError
// is fapbayes.InputError (a ValueError) with the same message as the CLI's;
// a write that fails is an OSError; a wrong shape or label a ValueError.
// Batch work releases the GIL.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "classify/classifier.hpp"
#include "core/error.hpp"
#include "core/labels.hpp"
#include "core/output.hpp"
#include "core/parallel.hpp"
#include "core/random.hpp"
#include "core/version.hpp"
#include "detect/detect.hpp"
#include "detect/image_io.hpp"
#include "eval/classify_rows.hpp"
#include "landmarks/dataset.hpp"
#include "landmarks/landmark_io.hpp"
#include "measure/fap_source.hpp"
#include "measure/measure.hpp"
#include "measure/neutral_face.hpp"
#include "model/import.hpp"
#include "model/model_io.hpp"
#include "model/train.hpp"
#include "mpeg4/faps.hpp"
#include "mpeg4/ibug68.hpp"
#include "synth/dataset_synth.hpp"
#include "synth/sampler.hpp"
#include "timeline/timeline.hpp"

namespace py = pybind11;

namespace fapbayes::python {
namespace {

using Strided = Eigen::Stride<Eigen::Dynamic, Eigen::Dynamic>;
using ConstMap = Eigen::Map<const Eigen::MatrixXd, 0, Strided>;

[[noreturn]] void ValueError(const std::string& message) { throw py::value_error(message); }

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

// Rows x columns of a 2-D float64 array, read in place when its strides are
// whole elements (a C- or Fortran-ordered array, or a slice of one).
struct Samples {
  py::array_t<double> array;  // keeps the memory alive
  const double* data = nullptr;
  Eigen::Index rows = 0, cols = 0, row_step = 0, col_step = 0;
  ConstMap Map() const { return ConstMap(data, rows, cols, Strided(col_step, row_step)); }
};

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

// Labels: None (unknown for every row), one string for every row, or one per row.
template <typename T>
std::vector<T> Labels(py::handle obj, std::size_t n, const std::string& what, T unknown, std::optional<T> (*parse)(std::string_view), const char* expected) {
  if (obj.is_none()) return std::vector<T>(n, unknown);
  const auto one = [&](py::handle item, const std::string& where) {
    if (!py::isinstance<py::str>(item)) ValueError(where + ": expected " + std::string(expected) + ", found " + std::string(py::repr(item)));
    const std::string text = item.cast<std::string>();
    const std::optional<T> v = parse(text);
    if (!v) ValueError(where + ": expected " + std::string(expected) + ", found '" + text + "'");
    return *v;
  };
  if (py::isinstance<py::str>(obj)) return std::vector<T>(n, one(obj, what));
  const py::sequence seq = py::reinterpret_borrow<py::sequence>(py::module_::import("builtins").attr("list")(obj));
  if (seq.size() != n) ValueError(what + ": expected one label per sample (" + std::to_string(n) + "), found " + std::to_string(seq.size()));
  std::vector<T> out(n);
  for (std::size_t k = 0; k < n; ++k) out[k] = one(seq[k], what + "[" + std::to_string(k) + "]");
  return out;
}

std::optional<Emotion> ParseEmotionLabel(std::string_view t) { return ParseEmotion(t); }
std::optional<Gender> ParseGenderLabel(std::string_view t) { return ParseGender(t); }
std::optional<Intensity> ParseIntensityLabel(std::string_view t) { return ParseIntensity(t); }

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

// Predictions as arrays: emotion and intensity codes (the enums' values; -1
// where the row failed), posteriors in `columns` order, and the failures.
py::dict PredictionArrays(const RowPredictions& p, const std::vector<Emotion>& columns) {
  const auto n = static_cast<py::ssize_t>(p.size()), K = static_cast<py::ssize_t>(columns.size());
  py::array_t<std::int8_t> emotion(n), intensity(n);
  py::array_t<double> posterior({n, K}), log_posterior({n, K});
  py::list errors;
  {
    std::int8_t* e = emotion.mutable_data();
    std::int8_t* i = intensity.mutable_data();
    double* post = posterior.mutable_data();
    double* logp = log_posterior.mutable_data();
    py::gil_scoped_release release;
    for (py::ssize_t k = 0; k < n; ++k) {
      const auto r = static_cast<std::size_t>(k);
      if (!p.ok(r)) {
        e[k] = -1;
        i[k] = -1;
        std::fill(post + k * K, post + (k + 1) * K, std::nan(""));
        std::fill(logp + k * K, logp + (k + 1) * K, std::nan(""));
        continue;
      }
      const Prediction& pr = p.prediction(r);
      e[k] = static_cast<std::int8_t>(pr.emotion);
      i[k] = static_cast<std::int8_t>(pr.intensity);
      for (py::ssize_t c = 0; c < K; ++c) {
        post[k * K + c] = pr.posterior[static_cast<std::size_t>(columns[static_cast<std::size_t>(c)])];
        logp[k * K + c] = pr.log_posterior[static_cast<std::size_t>(columns[static_cast<std::size_t>(c)])];
      }
    }
  }
  for (std::size_t k = 0; k < p.size(); ++k) {
    if (!p.ok(k)) errors.append(py::make_tuple(k, p.error(k)));
  }
  py::dict out;
  out["emotion"] = emotion;
  out["intensity"] = intensity;
  out["posterior"] = posterior;
  out["log_posterior"] = log_posterior;
  out["columns"] = Names(columns);
  out["errors"] = errors;
  return out;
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

// A classifier with the options it was made with (for pickling).
struct PyClassifier {
  std::shared_ptr<const Classifier> classifier;
  std::string covariance;  // as asked: "" = the model's default
  std::string priors;
  double var_smoothing;
  std::string variance;
};

PyClassifier MakePyClassifier(const Model& model, const std::string& covariance, const std::string& priors, double var_smoothing,
                              const std::string& variance) {
  ClassifierOptions o;
  try {
    o = ParseClassifierOptions(covariance, priors, var_smoothing, variance);
  } catch (const SettingError& e) {
    ValueError(e.setting + ": " + e.what());
  }
  return {std::shared_ptr<const Classifier>(MakeClassifier(model, o, "the model")), covariance, priors, var_smoothing, variance};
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

// The rows of m in chunks of `chunk` rows, on every core when there is more
// than one: fn(first row, the chunk's rows), any thread, chunks in any order.
template <typename Fn>
void ForEachChunk(const ConstMap& m, Eigen::Index chunk, Fn&& fn) {
  const auto chunks = static_cast<std::size_t>((m.rows() + chunk - 1) / chunk);
  ParallelFor(chunks, chunks > 1 ? 0 : 1, [&](std::size_t k) {
    const Eigen::Index r0 = static_cast<Eigen::Index>(k) * chunk;
    fn(r0, m.middleRows(r0, std::min(chunk, m.rows() - r0)));
  });
}

// One gender and intensity for every row: the batch entry point on chunks
// of rows (on every core), each chunk's predictions written straight into
// the arrays while they are in cache.
py::dict ClassifyUniform(const Classifier& c, const Samples& X, Gender gender, Intensity intensity, const std::vector<Emotion>& columns) {
  const auto n = static_cast<py::ssize_t>(X.rows), K = static_cast<py::ssize_t>(columns.size());
  py::array_t<std::int8_t> emotion(n), predicted_intensity(n);
  py::array_t<double> posterior({n, K}), log_posterior({n, K});
  std::int8_t* e = emotion.mutable_data();
  std::int8_t* in = predicted_intensity.mutable_data();
  double* post = posterior.mutable_data();
  double* logp = log_posterior.mutable_data();
  {
    py::gil_scoped_release release;
    ForEachChunk(X.Map(), 4096, [&](Eigen::Index r0, const auto& block) {
      thread_local std::vector<Prediction> buffer;
      c.ClassifyBatch(block, gender, intensity, buffer);
      for (Eigen::Index r = 0; r < block.rows(); ++r) {
        const Prediction& p = buffer[static_cast<std::size_t>(r)];
        const Eigen::Index row = r0 + r;
        e[row] = static_cast<std::int8_t>(p.emotion);
        in[row] = static_cast<std::int8_t>(p.intensity);
        for (py::ssize_t col = 0; col < K; ++col) {
          const auto slot = static_cast<std::size_t>(columns[static_cast<std::size_t>(col)]);
          post[row * K + col] = p.posterior[slot];
          logp[row * K + col] = p.log_posterior[slot];
        }
      }
    });
  }
  py::dict out;
  out["emotion"] = emotion;
  out["intensity"] = predicted_intensity;
  out["posterior"] = posterior;
  out["log_posterior"] = log_posterior;
  out["columns"] = Names(columns);
  out["errors"] = py::list();
  return out;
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

}  // namespace
}  // namespace fapbayes::python

PYBIND11_MODULE(_fapbayes, m) {
  using namespace fapbayes;
  using namespace fapbayes::python;
  m.doc() = "fapbayes: facial expressions of emotion through MPEG-4 FAPs (native part; use the fapbayes package)";
  static py::exception<InputError> input_error(m, "InputError", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      input_error(e.what());
    } catch (const UsageError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const WriteError& e) {
      PyErr_SetString(PyExc_OSError, e.what());
    }
  });

  m.def("version", [] { return std::string(Version()); });
  m.def("emotion_names", [] {
    py::list out;
    for (const auto& info : Emotions()) out.append(std::string(info.name));
    return out;
  });
  m.def("intensity_names", [] {
    py::list out;
    for (Intensity i : {Intensity::kMild, Intensity::kStrong, Intensity::kNone, Intensity::kUnknown}) out.append(std::string(Name(i)));
    return out;
  });
  m.def("parse_emotion", [](const std::string& text) -> py::object {
    const std::optional<Emotion> e = ParseEmotion(text);
    return e ? py::object(py::str(std::string(Name(*e)))) : py::object(py::none());
  });
  m.def("measured_faps", [](const std::string& measurement) { return MeasurementFrom(measurement).faps; }, py::arg("measurement") = "ckplus-reference");
  m.def("fap_names", [](const std::vector<int>& faps) {
    for (int f : faps) {
      if (f < 1 || f > kNumFaps) ValueError("faps: " + std::to_string(f) + " is not a FAP number (1..68)");
    }
    return FapNames(faps);
  });
  m.def("default_model_path", [](const std::string& reference) { return DefaultModelPath(ReferenceFrom(reference)); });
  m.def("default_neutral_face_path", [] { return DefaultNeutralFacePath(); });

  // --- landmarks
  m.def("read_landmarks", [](const std::string& path) {
    const LandmarkFile file = [&] {
      py::gil_scoped_release release;
      return ReadLandmarkFile(path);
    }();
    std::vector<const LandmarkSet*> sets;
    for (const LandmarkSet& s : file.sets) {
      Require68(s, path);
      sets.push_back(&s);
    }
    return py::make_tuple(std::string(Name(file.format)), ArrayFromSets(sets), file.skipped);
  });
  m.def(
      "read_dataset",
      [](const std::string& path, bool keep_unlabelled, int threads) {
        std::vector<Sample> samples;
        std::vector<std::string> errors;
        BatchSummary summary;
        {
          py::gil_scoped_release release;
          auto reader = DatasetReader::Open(path);
          reader->KeepUnlabelled(keep_unlabelled);
          BatchOptions o;
          o.threads = threads;
          o.on_error = [&](const InputError& e) { errors.push_back(e.what()); };
          summary = ForEachSample(*reader, o, [&](const Sample& s) {
            if (s.has_neutral()) Require68(s.neutral, s.ref.neutral);
            Require68(s.expressive, s.ref.expressive);
            samples.push_back(s);
          });
        }
        std::vector<SampleRef> refs;
        std::vector<const LandmarkSet*> neutral, expressive;
        for (const Sample& s : samples) {
          refs.push_back(s.ref);
          neutral.push_back(&s.neutral);
          expressive.push_back(&s.expressive);
        }
        py::dict out = DatasetArrays(refs, neutral, expressive);
        out["errors"] = Errors(errors);
        out["skipped"] = summary.skipped;
        out["skip_reasons"] = summary.skip_reasons;
        return out;
      },
      py::arg("path"), py::arg("keep_unlabelled") = false, py::arg("threads") = 0);

  // --- measurement
  m.def(
      "measure_faps",
      [](py::handle expressive, py::handle neutral, const std::string& measurement, const std::string& mean_face) {
        const MeasureOptions o = MeasurementFrom(measurement);
        const std::vector<LandmarkSet> e = SetsFromArray(expressive, "expressive");
        std::vector<LandmarkSet> n;
        if (!neutral.is_none()) {
          n = SetsFromArray(neutral, "neutral");
          if (n.size() != e.size()) ValueError("neutral: " + std::to_string(n.size()) + " faces for " + std::to_string(e.size()) + " expressive faces");
        }
        const auto F = static_cast<py::ssize_t>(o.faps.size());
        py::array_t<double> out({static_cast<py::ssize_t>(e.size()), F});
        double* d = out.mutable_data();
        std::vector<std::string> errors(e.size());
        {
          py::gil_scoped_release release;
          const MeanFaceReference reference(mean_face.empty() ? DefaultNeutralFacePath() : mean_face);
          const std::optional<PreparedNeutral> mean = n.empty() ? std::optional<PreparedNeutral>(std::in_place, reference.landmarks(), o) : std::nullopt;
          ParallelFor(e.size(), e.size() >= 256 ? 0 : 1, [&](std::size_t k) {
            try {
              const std::string name = "sample " + std::to_string(k);
              const Eigen::VectorXd v = (mean ? mean->Measure(e[k], name) : MeasureFaps(n[k], e[k], o, name)).values;
              std::copy(v.data(), v.data() + F, d + static_cast<py::ssize_t>(k) * F);
            } catch (const InputError& err) {
              errors[k] = err.what();
            }
          });
        }
        for (const std::string& err : errors) {
          if (!err.empty()) throw InputError("measure_faps", err);
        }
        return out;
      },
      py::arg("expressive"), py::arg("neutral") = py::none(), py::arg("measurement") = "ckplus-reference", py::arg("mean_face") = "");
  m.def(
      "extract",
      [](const std::string& path, const std::string& measurement, bool keep_unlabelled, int threads, const std::string& mean_face) {
        std::vector<FapRow> rows;
        std::vector<std::string> errors;
        std::vector<int> faps;
        std::string measured_with;
        BatchSummary summary;
        {
          py::gil_scoped_release release;
          auto source = FapSource::Open(path, MeasurementFrom(measurement), {}, MeanFaceReference(mean_face.empty() ? DefaultNeutralFacePath() : mean_face),
                                        keep_unlabelled);
          faps = source->faps();
          measured_with = source->measurement();
          BatchOptions o;
          o.threads = threads;
          o.on_error = [&](const InputError& e) { errors.push_back(e.what()); };
          summary = source->ForEach(o, [&](const FapRow& r) { rows.push_back(r); });
        }
        const auto n = static_cast<py::ssize_t>(rows.size()), F = static_cast<py::ssize_t>(faps.size());
        py::array_t<double> values({n, F});
        double* d = values.mutable_data();
        py::list id, subject, emotion, intensity, gender, reference;
        for (py::ssize_t k = 0; k < n; ++k) {
          const FapRow& r = rows[static_cast<std::size_t>(k)];
          std::copy(r.values.data(), r.values.data() + F, d + k * F);
          id.append(r.id);
          subject.append(r.subject);
          emotion.append(r.emotion ? std::string(Name(*r.emotion)) : std::string("unknown"));
          intensity.append(std::string(Name(r.intensity)));
          gender.append(std::string(Name(r.gender)));
          reference.append(std::string(Name(r.reference)));
        }
        py::dict out;
        out["values"] = values;
        out["faps"] = faps;
        out["id"] = id;
        out["subject"] = subject;
        out["emotion"] = emotion;
        out["intensity"] = intensity;
        out["gender"] = gender;
        out["reference"] = reference;
        out["measurement"] = measured_with;
        out["errors"] = Errors(errors);
        out["skipped"] = summary.skipped;
        return out;
      },
      py::arg("path"), py::arg("measurement") = "ckplus-reference", py::arg("keep_unlabelled") = true, py::arg("threads") = 0, py::arg("mean_face") = "");

  // --- models
  py::class_<Model>(m, "Model")
      .def_static("load", [](const std::string& path) {
        py::gil_scoped_release release;
        return ReadModel(path);
      })
      .def_static("from_json", [](const std::string& text, const std::string& where) { return ParseModel(text, where); }, py::arg("text"),
                  py::arg("where") = "model text")
      .def_static(
          "import_statistics",
          [](const std::string& path, const std::string& reference, const std::string& measurement, const std::string& notes) {
            const bool folder = std::filesystem::is_directory(path);
            const std::string name = std::filesystem::path(path).lexically_normal().filename().string();
            Provenance p{folder ? name + "/cells.csv + " + name + "/scatter.csv, reference " + reference : name, Today(), MeasurementFrom(measurement).name,
                         notes};
            if (!folder && reference != "own-neutral") ValueError("reference: only ckplus-2 folders have a reference to choose; " + path + " is a file");
            py::gil_scoped_release release;
            return folder ? ImportCkplus2(path, reference, p) : ImportStatisticsCsv(path, p);
          },
          py::arg("path"), py::arg("reference") = "own-neutral", py::arg("measurement") = "ckplus-reference", py::arg("notes") = "")
      .def("save",
           [](const Model& model, const std::string& path) {
             py::gil_scoped_release release;
             WriteModel(model, path);
           })
      .def("to_json", [](const Model& model) { return FormatModel(model); })
      .def_property_readonly("faps", &Model::faps)
      .def_property_readonly("fap_names", [](const Model& model) { return FapNames(model.faps()); })
      .def_property_readonly("emotions", [](const Model& model) { return Names(model.Emotions()); })
      .def_property_readonly("has_scatter", &Model::has_scatter)
      .def_property_readonly("provenance",
                             [](const Model& model) {
                               py::dict d;
                               d["source"] = model.provenance.source;
                               d["created"] = model.provenance.created;
                               d["measurement"] = model.provenance.measurement;
                               d["notes"] = model.provenance.notes;
                               d["reference"] = std::string(Name(model.provenance.reference));
                               d["software"] = model.provenance.software;
                               return d;
                             })
      .def("cells",
           [](const Model& model) {
             const auto C = static_cast<py::ssize_t>(model.cells().size()), F = static_cast<py::ssize_t>(model.num_faps());
             py::array_t<double> n({C, F}), mean({C, F}), sd({C, F}), m2({C, F});
             double *dn = n.mutable_data(), *dmean = mean.mutable_data(), *dsd = sd.mutable_data(), *dm2 = m2.mutable_data();
             py::list keys;
             py::ssize_t c = 0;
             for (const auto& [key, cell] : model.cells()) {
               keys.append(py::make_tuple(std::string(Name(key.emotion)), std::string(Name(key.gender)), std::string(Name(key.intensity))));
               for (py::ssize_t f = 0; f < F; ++f) {
                 const std::optional<FapStats>& s = cell[static_cast<std::size_t>(f)];
                 const double nan = std::nan("");
                 dn[c * F + f] = s ? s->n : nan;
                 dmean[c * F + f] = s ? s->mean : nan;
                 dsd[c * F + f] = s ? s->sd : nan;
                 dm2[c * F + f] = s && s->has_counts() ? s->m2 : nan;
               }
               ++c;
             }
             py::dict out;
             out["keys"] = keys;
             out["n"] = n;
             out["mean"] = mean;
             out["sd"] = sd;
             out["m2"] = m2;
             return out;
           })
      .def(
          "scatter",
          [](const Model& model, const std::string& emotion, const std::string& gender, const std::string& intensity) -> py::object {
            const std::optional<Emotion> e = ParseEmotion(emotion);
            const std::optional<CellGender> g = gender == "female" ? std::optional(CellGender::kFemale)
                                                : gender == "male" ? std::optional(CellGender::kMale)
                                                : gender == "mixt" ? std::optional(CellGender::kMixt)
                                                                   : std::nullopt;
            const std::optional<Intensity> i = ParseIntensity(intensity);
            if (!e) ValueError("emotion: expected one of " + EmotionNameList() + ", found '" + emotion + "'");
            if (!g) ValueError("gender: expected female, male or mixt (a cell's gender), found '" + gender + "'");
            if (!i) ValueError("intensity: expected mild, strong or none, found '" + intensity + "'");
            const Eigen::MatrixXd* s = model.FindScatter({*e, *g, *i});
            if (!s) return py::none();
            py::array_t<double> out({s->rows(), s->cols()});
            Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(out.mutable_data(), s->rows(), s->cols()) = *s;
            return std::move(out);
          },
          py::arg("emotion"), py::arg("gender") = "mixt", py::arg("intensity") = "strong")
      .def("counts",
           [](const Model& model) {
             py::dict out;
             for (const auto& [key, n] : model.counts()) out[py::make_tuple(std::string(Name(key.first)), std::string(Name(key.second)))] = n;
             return out;
           })
      .def(py::pickle([](const Model& model) { return FormatModel(model); }, [](const std::string& text) { return ParseModel(text, "pickled model"); }));

  m.def(
      "train",
      [](py::handle X, py::handle emotion, py::handle gender, py::handle intensity, std::vector<int> faps, const std::string& measurement,
         const std::string& reference, bool scatter, const std::string& source) {
        if (faps.empty()) faps = MeasurementFrom(measurement).faps;
        for (int f : faps) {
          if (f < 1 || f > kNumFaps) ValueError("faps: " + std::to_string(f) + " is not a FAP number (1..68)");
        }
        const Samples s = AsSamples(X, "X", static_cast<Eigen::Index>(faps.size()));
        const auto n = static_cast<std::size_t>(s.rows);
        const std::vector<Emotion> e = Labels<Emotion>(emotion, n, "emotion", Emotion::kAnger, ParseEmotionLabel, ("an emotion (" + EmotionNameList() + ")").c_str());
        const std::vector<Gender> g = Labels<Gender>(gender, n, "gender", Gender::kUnknown, ParseGenderLabel, "female, male or unknown");
        const std::vector<Intensity> i = Labels<Intensity>(intensity, n, "intensity", Intensity::kStrong, ParseIntensityLabel, "mild, strong or none");
        if (n == 0) ValueError("X: no samples to train on");
        Provenance p(source, Today(), measurement);
        p.reference = ReferenceFrom(reference);
        p.notes = "trained by fapbayes on " + std::to_string(n) + " samples";
        py::gil_scoped_release release;
        Trainer trainer(faps, scatter);
        const ConstMap map = s.Map();
        Eigen::VectorXd row(static_cast<Eigen::Index>(faps.size()));
        for (std::size_t k = 0; k < n; ++k) {
          row = map.row(static_cast<Eigen::Index>(k)).transpose();
          for (Eigen::Index f = 0; f < row.size(); ++f) {
            if (std::isinf(row[f])) throw InputError("X", k + 1, "FAP " + FapColumnName(faps[static_cast<std::size_t>(f)]) + " is infinite: expected a finite number, or NaN where unavailable");
          }
          if (!trainer.Add(e[k], g[k], i[k], row)) {
            throw InputError("sample " + std::to_string(k), std::string(Name(e[k])) + " needs an intensity (mild or strong), found " + std::string(Name(i[k])));
          }
        }
        if (trainer.added() == 0) {
          py::gil_scoped_acquire acquire;
          ValueError("X: every row has NaN: the shared covariance needs complete rows (scatter=False, covariance='diagonal', uses every available value)");
        }
        return trainer.Finish(p);
      },
      py::arg("X"), py::arg("emotion"), py::arg("gender") = py::none(), py::arg("intensity") = "strong", py::arg("faps") = std::vector<int>{},
      py::arg("measurement") = "ckplus-reference", py::arg("reference") = "own-neutral", py::arg("scatter") = true, py::arg("source") = "arrays from Python");
  m.def("merge", [](const std::vector<Model>& models) {
    if (models.empty()) ValueError("models: nothing to merge");
    Model out = models[0];
    for (std::size_t k = 1; k < models.size(); ++k) out = MergeModels(out, models[k], k == 1 ? "model 0" : "models 0.." + std::to_string(k - 1), "model " + std::to_string(k));
    return out;
  });

  // --- classification
  py::class_<PyClassifier>(m, "Classifier")
      .def(py::init(&MakePyClassifier), py::arg("model"), py::arg("covariance") = "", py::arg("priors") = "uniform", py::arg("var_smoothing") = 1e-9,
           py::arg("variance") = "sample")
      .def_property_readonly("classes", [](const PyClassifier& c) { return Names(c.classifier->classes()); })
      .def_property_readonly("covariance", [](const PyClassifier& c) { return std::string(Name(c.classifier->covariance())); })
      .def_property_readonly("description", [](const PyClassifier& c) { return c.classifier->Description(); })
      .def_property_readonly("model", [](const PyClassifier& c) { return c.classifier->model(); })
      .def_property_readonly("num_faps", [](const PyClassifier& c) { return c.classifier->model().num_faps(); })
      .def(
          "classify",
          [](const PyClassifier& c, py::handle X, py::handle gender, py::handle intensity, py::handle columns) {
            const Samples s = AsSamples(X, "X", c.classifier->model().num_faps());
            const std::vector<Emotion> cols = ColumnsFrom(columns, *c.classifier);
            if (UniformLabels(gender, intensity)) return ClassifyUniform(*c.classifier, s, OneGender(gender), OneIntensity(intensity), cols);
            return PredictionArrays(ClassifyArray(*c.classifier, s, gender, intensity), cols);
          },
          py::arg("X"), py::arg("gender") = py::none(), py::arg("intensity") = py::none(), py::arg("columns") = py::none())
      .def(
          "predict",
          [](const PyClassifier& c, py::handle X, py::handle gender, py::handle intensity, py::handle labels) {
            const Samples s = AsSamples(X, "X", c.classifier->model().num_faps());
            py::array_t<std::int8_t> codes(static_cast<py::ssize_t>(s.rows));
            std::int8_t* d = codes.mutable_data();
            if (!UniformLabels(gender, intensity)) {
              const RowPredictions p = ClassifyArray(*c.classifier, s, gender, intensity);
              for (std::size_t k = 0; k < p.size(); ++k) {
                if (!p.ok(k)) throw InputError("sample " + std::to_string(k), p.error(k));
                d[k] = static_cast<std::int8_t>(p.prediction(k).emotion);
              }
            } else {
              const Gender g = OneGender(gender);
              const Intensity i = OneIntensity(intensity);
              py::gil_scoped_release release;
              ForEachChunk(s.Map(), 8192, [&](Eigen::Index r0, const auto& block) {
                const std::vector<Emotion> e = c.classifier->PredictBatch(block, g, i);
                std::int8_t* to = d + r0;  // a local pointer: stores through int8 could alias a captured one, which then reloads per row
                const Emotion* from = e.data();
                for (Eigen::Index r = 0; r < block.rows(); ++r) to[r] = static_cast<std::int8_t>(from[r]);
              });
            }
            return labels.is_none() ? py::array(codes) : LabelsOfCodes(codes, labels);
          },
          py::arg("X"), py::arg("gender") = py::none(), py::arg("intensity") = py::none(), py::arg("labels") = py::none())
      .def(
          "classify_faces",
          [](const PyClassifier& c, py::handle faces, const std::string& measurement, const std::string& mean_face, const std::string& where) {
            const std::vector<LandmarkSet> sets = SetsFromArray(faces, "faces");
            const MeasureOptions o = MeasurementFrom(measurement);
            const ColumnSelection columns(o.faps, c.classifier->model().faps(), "the measurement");
            RowPredictions p;
            {
              py::gil_scoped_release release;
              const MeanFaceReference reference(mean_face.empty() ? DefaultNeutralFacePath() : mean_face);
              p = ClassifyFaces(*c.classifier, sets, reference.landmarks(), o, columns, where);
            }
            return PredictionArrays(p, ColumnsFrom(py::none(), *c.classifier));
          },
          py::arg("faces"), py::arg("measurement") = "ckplus-reference", py::arg("mean_face") = "", py::arg("where") = "image")
      .def(py::pickle(
          [](const PyClassifier& c) { return py::make_tuple(FormatModel(c.classifier->model()), c.covariance, c.priors, c.var_smoothing, c.variance); },
          [](const py::tuple& t) {
            if (t.size() != 5) ValueError("a pickled fapbayes Classifier has 5 fields, found " + std::to_string(t.size()));
            return MakePyClassifier(ParseModel(t[0].cast<std::string>(), "pickled classifier"), t[1].cast<std::string>(), t[2].cast<std::string>(),
                                    t[3].cast<double>(), t[4].cast<std::string>());
          }));

  // --- detection
  py::class_<FaceLandmarker>(m, "FaceLandmarker")
      .def(py::init([](const std::string& predictor, int upsample, double threshold) {
             if (upsample < 0 || upsample > 3) ValueError("upsample: expected 0 to 3, found " + std::to_string(upsample));
             DetectOptions o;
             o.predictor = predictor.empty() ? kDefaultPredictorPath : predictor;
             o.upsample = upsample;
             o.threshold = threshold;
             py::gil_scoped_release release;
             return std::make_unique<FaceLandmarker>(o);
           }),
           py::arg("predictor") = "", py::arg("upsample") = 1, py::arg("threshold") = 0.0)
      .def(
          "detect",
          [](const FaceLandmarker& landmarker, py::handle image, const std::string& name) {
            if (!py::isinstance<py::array>(image) || py::reinterpret_borrow<py::array>(image).dtype().kind() != 'u' ||
                py::reinterpret_borrow<py::array>(image).itemsize() != 1) {
              ValueError("image: expected a numpy array of dtype uint8, shape (H, W) or (H, W, 3)");
            }
            const py::array_t<std::uint8_t> a = py::array_t<std::uint8_t, py::array::c_style>::ensure(image);  // copies a strided view
            if (!((a.ndim() == 2) || (a.ndim() == 3 && a.shape(2) == 3)) || a.shape(0) < 1 || a.shape(1) < 1) {
              ValueError("image: expected shape (H, W) or (H, W, 3), found " + ShapeText(a));
            }
            ImageFaces faces;
            {
              py::gil_scoped_release release;
              const int rows = static_cast<int>(a.shape(0)), cols = static_cast<int>(a.shape(1));
              cv::Mat bgr;
              if (a.ndim() == 2) {
                cv::cvtColor(cv::Mat(rows, cols, CV_8UC1, const_cast<std::uint8_t*>(a.data())), bgr, cv::COLOR_GRAY2BGR);
              } else {
                bgr = cv::Mat(rows, cols, CV_8UC3, const_cast<std::uint8_t*>(a.data()));
              }
              faces = landmarker.DetectImage(bgr, name);
            }
            std::vector<const LandmarkSet*> sets;
            const auto k = static_cast<py::ssize_t>(faces.faces.size());
            py::array_t<double> boxes({k, py::ssize_t{4}}), scores(k);
            for (py::ssize_t j = 0; j < k; ++j) {
              const LandmarkSet& s = faces.faces[static_cast<std::size_t>(j)];
              sets.push_back(&s);
              const FaceBox& b = *s.box;
              double* row = boxes.mutable_data() + j * 4;
              row[0] = b.left;
              row[1] = b.top;
              row[2] = b.width;
              row[3] = b.height;
              scores.mutable_data()[j] = b.score.value_or(std::nan(""));
            }
            py::dict out;
            out["landmarks"] = ArrayFromSets(sets);
            out["boxes"] = boxes;
            out["scores"] = scores;
            return out;
          },
          py::arg("image"), py::arg("name") = "image");

  m.def("read_image", [](const std::string& path) {
    cv::Mat rgb;
    {
      py::gil_scoped_release release;
      cv::cvtColor(ReadImage(path), rgb, cv::COLOR_BGR2RGB);
    }
    py::array_t<std::uint8_t> out({static_cast<py::ssize_t>(rgb.rows), static_cast<py::ssize_t>(rgb.cols), py::ssize_t{3}});
    for (int r = 0; r < rgb.rows; ++r) std::copy(rgb.ptr<std::uint8_t>(r), rgb.ptr<std::uint8_t>(r) + rgb.cols * 3, out.mutable_data() + static_cast<std::size_t>(r) * rgb.cols * 3);
    return out;
  });

  // --- timelines
  m.def(
      "timeline",
      [](py::handle landmarks, py::handle times, double fps, const std::string& neutral, double stay, int lag, py::object own_model, py::object mean_model,
         const std::string& measurement, const std::string& mean_face, const std::string& source) {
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
        TimelineOptions o;
        o.neutral = ParseNeutralSpec(neutral);
        if (!(stay > 0 && stay < 1)) ValueError("stay: expected a probability in (0, 1), found " + std::to_string(stay));
        o.filter.stay = stay;
        if (lag < -1) ValueError("lag: expected -1 (offline) or a number of frames >= 0");
        o.lag = lag;
        o.measure = MeasurementFrom(measurement);
        std::unique_ptr<Classifier> own, mean;
        LandmarkSet face;
        Timeline tl;
        {
          const Model* own_m = own_model.is_none() ? nullptr : own_model.cast<const Model*>();
          const Model* mean_m = mean_model.is_none() ? nullptr : mean_model.cast<const Model*>();
          py::gil_scoped_release release;
          if (o.neutral.kind != NeutralSpec::Kind::kMean) {
            const Model m = own_m ? *own_m : ReadModel(DefaultModelPath());
            if (m.provenance.reference != Reference::kOwnNeutral) throw InputError("model", "the own-neutral model is needed, found a mean-neutral one");
            own = MakeClassifier(WithNeutralAtRest(m, "the own-neutral model"), {}, "the own-neutral model");
          }
          if (o.neutral.kind == NeutralSpec::Kind::kMean || o.neutral.kind == NeutralSpec::Kind::kAuto) {
            const Model m = mean_m ? *mean_m : ReadModel(DefaultMeanNeutralModelPath());
            if (m.provenance.reference != Reference::kMeanNeutral) throw InputError("mean_model", "the mean-neutral model is needed, found an own-neutral one");
            mean = MakeClassifier(m, {}, "the mean-neutral model");
            face = MeanFaceReference(mean_face.empty() ? DefaultNeutralFacePath() : mean_face).landmarks();
          }
          tl = RunTimeline(seq, own.get(), mean.get(), face, o);
        }
        const std::vector<Emotion> columns = PosteriorColumns(true);
        const auto K = static_cast<py::ssize_t>(columns.size()), n = static_cast<py::ssize_t>(T), F = static_cast<py::ssize_t>(o.measure.faps.size());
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
        py::dict out;
        out["time"] = time;
        out["emotion"] = emotion;
        out["intensity"] = intensity;
        out["posterior"] = filtered;
        out["raw"] = raw;
        out["faps"] = faps;
        out["status"] = status;
        out["errors"] = errors;
        out["events"] = events;
        out["columns"] = Names(columns);
        out["neutral_frames"] = tl.neutral_frames;
        out["neutral_used"] = neutral_used;
        out["neutral_n"] = neutral_n;
        out["reference"] = std::string(Name(tl.reference));
        return out;
      },
      py::arg("landmarks"), py::arg("times") = py::none(), py::arg("fps") = 25.0, py::arg("neutral") = "auto", py::arg("stay") = 0.5, py::arg("lag") = -1,
      py::arg("model") = py::none(), py::arg("mean_model") = py::none(), py::arg("measurement") = "ckplus-reference", py::arg("mean_face") = "",
      py::arg("source") = "arrays");

  // --- synthesis
  m.def(
      "sample_faps",
      [](const Model& model, const std::string& emotion, int n, const std::string& gender, const std::string& intensity, std::uint64_t seed,
         bool within_range) {
        if (n < 0) ValueError("n: expected a count >= 0, found " + std::to_string(n));
        const Emotion e = Labels<Emotion>(py::str(emotion), 1, "emotion", Emotion::kAnger, ParseEmotionLabel, "an emotion")[0];
        const Gender g = Labels<Gender>(py::str(gender), 1, "gender", Gender::kUnknown, ParseGenderLabel, "female, male or unknown")[0];
        const Intensity i = Labels<Intensity>(py::str(intensity), 1, "intensity", Intensity::kStrong, ParseIntensityLabel, "mild, strong or none")[0];
        const FapDistribution d = DistributionFor(model, e, g, i, "the model");
        const auto F = static_cast<py::ssize_t>(model.num_faps());
        py::array_t<double> out({static_cast<py::ssize_t>(n), F});
        double* data = out.mutable_data();
        py::gil_scoped_release release;
        Random rng(seed);
        for (int k = 0; k < n; ++k) {
          const Eigen::VectorXd v = SampleFaps(d, rng, within_range);
          std::copy(v.data(), v.data() + F, data + k * F);
        }
        return out;
      },
      py::arg("model"), py::arg("emotion"), py::arg("n"), py::arg("gender") = "unknown", py::arg("intensity") = "strong", py::arg("seed") = 1,
      py::arg("within_range") = false);
  m.def(
      "synthesize",
      [](const Model& model, const std::string& model_name, int per_class, int subjects, py::handle gender, py::handle intensity, double noise, bool pose,
         bool within_range, std::uint64_t seed, double face_size, const std::string& reference, const std::string& face_path) {
        if (per_class < 1 || subjects < 1) ValueError("per_class and subjects: expected counts >= 1");
        if (!(noise >= 0) || !(face_size > 0)) ValueError("noise >= 0 and face_size > 0 expected");
        SynthOptions o;
        o.per_class = per_class;
        o.subjects = subjects;
        if (!gender.is_none()) o.gender = Labels<Gender>(gender, 1, "gender", Gender::kUnknown, ParseGenderLabel, "female, male or unknown")[0];
        if (!intensity.is_none()) o.intensity = Labels<Intensity>(intensity, 1, "intensity", Intensity::kStrong, ParseIntensityLabel, "mild or strong")[0];
        o.noise = noise;
        o.pose = pose;
        o.within_range = within_range;
        o.seed = seed;
        o.face_size = face_size;
        o.reference = ReferenceFrom(reference);
        std::vector<SynthSample> samples;
        {
          py::gil_scoped_release release;
          const NeutralFace face = ReadNeutralFace(face_path.empty() ? DefaultNeutralFacePath() : face_path);
          GenerateSamples(model, face, o, model_name, [&](const SynthSample& s) { samples.push_back(s); });
        }
        std::vector<SampleRef> refs;
        std::vector<const LandmarkSet*> neutral, expressive;
        const auto n = static_cast<py::ssize_t>(samples.size()), F = static_cast<py::ssize_t>(model.num_faps());
        py::array_t<double> faps({n, F});
        for (py::ssize_t k = 0; k < n; ++k) {
          const SynthSample& s = samples[static_cast<std::size_t>(k)];
          SampleRef r;
          r.id = s.id;
          r.subject = s.subject;
          r.emotion = s.emotion;
          r.intensity = s.intensity;
          r.gender = s.gender;
          refs.push_back(r);
          neutral.push_back(&s.neutral);
          expressive.push_back(&s.expressive);
          std::copy(s.faps.data(), s.faps.data() + F, faps.mutable_data() + k * F);
        }
        py::dict out = DatasetArrays(refs, neutral, expressive);
        out["faps"] = faps;
        return out;
      },
      py::arg("model"), py::arg("model_name") = "model", py::arg("per_class") = 10, py::arg("subjects") = 5, py::arg("gender") = py::none(),
      py::arg("intensity") = py::none(), py::arg("noise") = 0.0, py::arg("pose") = false, py::arg("within_range") = false, py::arg("seed") = 1,
      py::arg("face_size") = 200.0, py::arg("reference") = "own-neutral", py::arg("face") = "");
}

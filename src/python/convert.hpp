// Conversions between numpy arrays / Python labels and the library's types,
// shared by the module's binding files (bind_*.cpp, one per area of the
// library). Conventions, as the library's: landmarks in pixels, image x
// right, y down, arrays of shape (68, 2) or (n, 68, 2) in iBUG order; FAPs
// in FAPU, one column per FAP (NaN = unavailable). A wrong shape, type or
// label is a ValueError naming the argument (`what`).
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "classify/classifier.hpp"
#include "core/labels.hpp"
#include "core/parallel.hpp"
#include "landmarks/dataset.hpp"
#include "landmarks/landmark_set.hpp"
#include "measure/measure.hpp"
#include "model/model.hpp"

namespace py = pybind11;

namespace fapbayes::python {

// The module's areas, each registering its functions and classes (module.cpp calls them in this order).
void BindLandmarks(py::module_& m);
void BindMeasurement(py::module_& m);
void BindModels(py::module_& m);
void BindClassification(py::module_& m);
void BindDetection(py::module_& m);
void BindTimelines(py::module_& m);
void BindSynthesis(py::module_& m);

using Strided = Eigen::Stride<Eigen::Dynamic, Eigen::Dynamic>;
using ConstMap = Eigen::Map<const Eigen::MatrixXd, 0, Strided>;

[[noreturn]] inline void ValueError(const std::string& message) { throw py::value_error(message); }

// "(2, 68)": an array's shape as numpy prints it.
std::string ShapeText(const py::array& a);

// obj as a float64 array; numbers of other types are converted (a copy), float64 arrays are not copied.
py::array_t<double> AsDoubles(py::handle obj, const std::string& what);

// Rows x columns of a 2-D float64 array, read in place when its strides are
// whole elements (a C- or Fortran-ordered array, or a slice of one).
struct Samples {
  py::array_t<double> array;  // keeps the memory alive
  const double* data = nullptr;
  Eigen::Index rows = 0, cols = 0, row_step = 0, col_step = 0;
  ConstMap Map() const { return ConstMap(data, rows, cols, Strided(col_step, row_step)); }
};
// A 2-D array of `want_cols` columns (one per model FAP).
Samples AsSamples(py::handle obj, const std::string& what, Eigen::Index want_cols);

// (68, 2) or (n, 68, 2) -> n 68-point sets; finite values only.
std::vector<LandmarkSet> SetsFromArray(py::handle obj, const std::string& what);
// n 68-point sets -> (n, 68, 2); sets without points (no neutral frame) are NaN.
py::array_t<double> ArrayFromSets(const std::vector<const LandmarkSet*>& sets);
// InputError naming `where` unless the set is the 68 iBUG points.
void Require68(const LandmarkSet& set, const std::string& where);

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
std::optional<Emotion> ParseEmotionLabel(std::string_view t);
std::optional<Gender> ParseGenderLabel(std::string_view t);
std::optional<Intensity> ParseIntensityLabel(std::string_view t);
// True when gender and intensity are each None or one string (the same for every row).
bool UniformLabels(py::handle gender, py::handle intensity);
Gender OneGender(py::handle gender);
Intensity OneIntensity(py::handle intensity);
// A model cell's key from its three names (a cell's gender: female, male or mixt).
CellKey CellKeyFrom(const std::string& emotion, const std::string& gender, const std::string& intensity);

Reference ReferenceFrom(const std::string& text);
MeasureOptions MeasurementFrom(const std::string& name);

py::list Names(const std::vector<Emotion>& emotions);
py::list FapNames(const std::vector<int>& faps);
py::list Errors(const std::vector<std::string>& errors);

// Predictions as numpy arrays, filled row by row (Set and SetFailed need
// not hold the GIL; rows apart may be filled from different threads):
// emotion and intensity codes (the enums' values; -1 where the row
// failed), posteriors and log posteriors in `columns` order (NaN where
// the row failed).
class PredictionArrays {
 public:
  PredictionArrays(py::ssize_t n, std::vector<Emotion> columns);
  void Set(py::ssize_t row, const Prediction& p);
  void SetFailed(py::ssize_t row);
  // {emotion, intensity, posterior, log_posterior, columns, errors}.
  py::dict Finish(py::list errors);

 private:
  std::vector<Emotion> columns_;
  py::array_t<std::int8_t> emotion_, intensity_;
  py::array_t<double> posterior_, log_posterior_;
  std::int8_t *e_, *i_;
  double *post_, *logp_;
};
// Row predictions as PredictionArrays, each failure (row, message) in errors.
py::dict PredictionsDict(const RowPredictions& p, const std::vector<Emotion>& columns);

// The posterior columns asked for (None: the classifier's, PosteriorColumns order).
std::vector<Emotion> ColumnsFrom(py::handle obj, const Classifier& c);

// A classifier with the options it was made with (for pickling).
struct PyClassifier {
  std::shared_ptr<const Classifier> classifier;
  std::string covariance;  // as asked: "" = the model's default
  std::string priors;
  double var_smoothing;
  std::string variance;
  double rda_alpha;
};
PyClassifier MakePyClassifier(const Model& model, const std::string& covariance, const std::string& priors, double var_smoothing, const std::string& variance,
                              double rda_alpha);

// Labels per row (or one for every row): samples grouped by gender and
// intensity (ClassifyMany), each row's failure kept.
RowPredictions ClassifyArray(const Classifier& c, const Samples& X, py::handle gender, py::handle intensity);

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
py::dict ClassifyUniform(const Classifier& c, const Samples& X, Gender gender, Intensity intensity, const std::vector<Emotion>& columns);

// labels[codes] for a 1-D array `labels` indexed by emotion code (any
// dtype), as numpy's take without its per-element dispatch and reference
// counting: the labels of a batch of predictions.
py::array LabelsOfCodes(const py::array_t<std::int8_t>& codes, py::handle labels_obj);

// A dataset's samples: {id, subject, emotion, intensity, gender, neutral, expressive (n, 68, 2)}.
py::dict DatasetArrays(const std::vector<SampleRef>& refs, const std::vector<const LandmarkSet*>& neutral, const std::vector<const LandmarkSet*>& expressive);

}  // namespace fapbayes::python

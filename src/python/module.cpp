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
#include "convert.hpp"
#include "core/error.hpp"
#include "core/labels.hpp"
#include "core/output.hpp"
#include "core/version.hpp"
#include "measure/neutral_face.hpp"
#include "model/model_io.hpp"
#include "mpeg4/faps.hpp"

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

  BindLandmarks(m);
  BindMeasurement(m);
  BindModels(m);
  BindClassification(m);
  BindDetection(m);
  BindTimelines(m);
  BindSynthesis(m);
}

// fapbayes._fapbayes, classification: The classifier: posteriors of FAP arrays and of faces.
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "convert.hpp"
#include "core/error.hpp"
#include "eval/classify_rows.hpp"
#include "measure/fap_source.hpp"
#include "measure/neutral_face.hpp"
#include "model/model_io.hpp"
#include "mpeg4/ibug68.hpp"

namespace fapbayes::python {

void BindClassification(py::module_& m) {
  py::class_<PyClassifier>(m, "Classifier")
      .def(py::init(&MakePyClassifier), py::arg("model"), py::arg("covariance") = "", py::arg("priors") = "uniform", py::arg("var_smoothing") = 1e-9,
           py::arg("variance") = "sample", py::arg("rda_alpha") = 0.5)
      .def_property_readonly("classes", [](const PyClassifier& c) { return Names(c.classifier->classes()); })
      .def_property_readonly("covariance", [](const PyClassifier& c) { return std::string(Name(c.classifier->covariance())); })
      .def_property_readonly("rda_alpha", [](const PyClassifier& c) { return c.rda_alpha; })
      .def_property_readonly("description", [](const PyClassifier& c) { return c.classifier->Description(); })
      .def_property_readonly("model", [](const PyClassifier& c) { return c.classifier->model(); })
      .def_property_readonly("num_faps", [](const PyClassifier& c) { return c.classifier->model().num_faps(); })
      .def(
          "classify",
          [](const PyClassifier& c, py::handle X, py::handle gender, py::handle intensity, py::handle columns) {
            const Samples s = AsSamples(X, "X", c.classifier->model().num_faps());
            const std::vector<Emotion> cols = ColumnsFrom(columns, *c.classifier);
            if (UniformLabels(gender, intensity)) return ClassifyUniform(*c.classifier, s, OneGender(gender), OneIntensity(intensity), cols);
            return PredictionsDict(ClassifyArray(*c.classifier, s, gender, intensity), cols);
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
            return PredictionsDict(p, ColumnsFrom(py::none(), *c.classifier));
          },
          py::arg("faces"), py::arg("measurement") = "ckplus-reference", py::arg("mean_face") = "", py::arg("where") = "image")
      .def(py::pickle(
          [](const PyClassifier& c) {
            return py::make_tuple(FormatModel(c.classifier->model()), c.covariance, c.priors, c.var_smoothing, c.variance, c.rda_alpha);
          },
          [](const py::tuple& t) {
            // 5 fields: pickled before rda_alpha existed (the default blend).
            if (t.size() != 5 && t.size() != 6) ValueError("a pickled fapbayes Classifier has 6 fields, found " + std::to_string(t.size()));
            return MakePyClassifier(ParseModel(t[0].cast<std::string>(), "pickled classifier"), t[1].cast<std::string>(), t[2].cast<std::string>(),
                                    t[3].cast<double>(), t[4].cast<std::string>(), t.size() == 6 ? t[5].cast<double>() : 0.5);
          }));
}

}  // namespace fapbayes::python

// fapbayes._fapbayes, models: Models: loaded, imported, trained, inspected, written, pickled.
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "convert.hpp"
#include "core/error.hpp"
#include "core/output.hpp"
#include "core/version.hpp"
#include "model/import.hpp"
#include "model/model_io.hpp"
#include "model/train.hpp"
#include "measure/fap_source.hpp"
#include "mpeg4/faps.hpp"

namespace fapbayes::python {

namespace {

// Every cell's statistics as (cells x FAPs) arrays n, mean, sd, m2 (NaN: no statistics; m2 only with counts), and the cells' keys.
py::dict CellsDict(const Model& model) {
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
}

// fapbayes.Model: loaded, imported, written, inspected, pickled.
void BindModelClass(py::module_& m) {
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
      .def("cells", &CellsDict)
      .def(
          "scatter",
          [](const Model& model, const std::string& emotion, const std::string& gender, const std::string& intensity) -> py::object {
            const Eigen::MatrixXd* s = model.FindScatter(CellKeyFrom(emotion, gender, intensity));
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
}

}  // namespace

void BindModels(py::module_& m) {
  BindModelClass(m);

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
}

}  // namespace fapbayes::python

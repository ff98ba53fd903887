// fapbayes._fapbayes, measurement: FAPs measured from landmark arrays, datasets and FAP tables.
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "convert.hpp"
#include "core/error.hpp"
#include "landmarks/dataset.hpp"
#include "landmarks/landmark_io.hpp"
#include "measure/fap_source.hpp"
#include "measure/measure.hpp"
#include "measure/neutral_face.hpp"
#include "mpeg4/faps.hpp"
#include "mpeg4/ibug68.hpp"

namespace fapbayes::python {

using namespace pybind11::literals;

void BindMeasurement(py::module_& m) {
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
        return py::dict("values"_a = values, "faps"_a = faps, "id"_a = id, "subject"_a = subject, "emotion"_a = emotion, "intensity"_a = intensity,
                        "gender"_a = gender, "reference"_a = reference, "measurement"_a = measured_with, "errors"_a = Errors(errors),
                        "skipped"_a = summary.skipped);
      },
      py::arg("path"), py::arg("measurement") = "ckplus-reference", py::arg("keep_unlabelled") = true, py::arg("threads") = 0, py::arg("mean_face") = "");
}

}  // namespace fapbayes::python

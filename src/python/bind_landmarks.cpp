// fapbayes._fapbayes, landmarks: Landmark files and datasets read into arrays (and written back).
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "convert.hpp"
#include "core/error.hpp"
#include "landmarks/dataset.hpp"
#include "landmarks/landmark_io.hpp"
#include "mpeg4/ibug68.hpp"

namespace fapbayes::python {

void BindLandmarks(py::module_& m) {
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
}

}  // namespace fapbayes::python

// fapbayes._fapbayes, synthesis: Synthesis: FAP samples and landmark datasets drawn from a model.
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "convert.hpp"
#include "core/error.hpp"
#include "core/random.hpp"
#include "measure/neutral_face.hpp"
#include "mpeg4/faps.hpp"
#include "synth/dataset_synth.hpp"
#include "synth/sampler.hpp"

namespace fapbayes::python {

void BindSynthesis(py::module_& m) {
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

}  // namespace fapbayes::python

#include "synth/dataset_synth.hpp"

#include <map>
#include <stdexcept>
#include <tuple>

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "core/error.hpp"
#include "core/output.hpp"
#include "core/text.hpp"
#include "landmarks/landmark_io.hpp"
#include "measure/fap_table.hpp"
#include "synth/face_synth.hpp"
#include "synth/sampler.hpp"

namespace fapbayes {

namespace fs = std::filesystem;

SynthFormat ParseSynthFormat(const std::string& name) {
  if (name == "ckplus") return SynthFormat::kCkplus;
  if (name == "pts") return SynthFormat::kPts;
  if (name == "fp") return SynthFormat::kFp;
  if (name == "fapcsv") return SynthFormat::kFapCsv;
  throw UsageError("unknown dataset format \"" + name + "\": expected ckplus, pts, fp or fapcsv");
}

namespace {
// SplitMix64: independent seeds for each subject and sample.
std::uint64_t Mix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

std::string Padded(int k, int width) {
  std::string s = std::to_string(k);
  return std::string(static_cast<std::size_t>(std::max(0, width - static_cast<int>(s.size()))), '0') + s;
}
}  // namespace

void GenerateSamples(const Model& model, const NeutralFace& face, const SynthOptions& options, const std::string& model_name,
                     const std::function<void(const SynthSample&)>& fn) {
  if (options.per_class < 1) throw UsageError("the samples per class must be at least 1");
  if (options.subjects < 1) throw UsageError("the number of subjects must be at least 1");
  if (!(options.noise >= 0)) throw UsageError("the landmark noise must be >= 0 pixels");
  std::vector<Intensity> intensities;
  if (options.intensity && *options.intensity != Intensity::kUnknown) {
    if (!model.HasIntensity(*options.intensity)) {
      throw InputError(model_name, "the model has no " + std::string(Name(*options.intensity)) + " cells to sample from");
    }
    intensities.push_back(*options.intensity);
  } else {
    for (Intensity i : kCellIntensities) {
      if (model.HasIntensity(i)) intensities.push_back(i);
    }
  }
  const bool single = options.reference == Reference::kMeanNeutral;
  if (single != (model.provenance.reference == Reference::kMeanNeutral)) {
    throw InputError(model_name, "the model's statistics were measured against the " + std::string(Name(model.provenance.reference)) +
                                     " reference; samples of the " + std::string(Name(options.reference)) + " reference cannot be drawn from it");
  }
  const LandmarkSet mean_face = MeanFaceLandmarks(face, "the mean neutral face");
  const bool alternate = !options.gender && model.HasGender(CellGender::kFemale) && model.HasGender(CellGender::kMale);
  const int width = std::max(3, static_cast<int>(std::to_string(options.subjects).size()));
  std::vector<LandmarkSet> neutrals;
  std::vector<Gender> genders;
  for (int s = 0; s < options.subjects; ++s) {
    Random rng(Mix(options.seed * 1000003ULL + static_cast<std::uint64_t>(s)));
    FaceOptions fo;
    fo.face_size = options.face_size;
    fo.centre = Eigen::Vector2d(1.6 * options.face_size, 1.6 * options.face_size);
    neutrals.push_back(SynthesizeNeutral(face, fo, rng));
    genders.push_back(options.gender ? *options.gender : alternate ? (s % 2 ? Gender::kMale : Gender::kFemale) : Gender::kUnknown);
  }
  // One distribution per label set (a full Gaussian costs a Cholesky factorisation).
  std::map<std::tuple<Emotion, Gender, Intensity>, FapDistribution> distributions;
  std::uint64_t index = 0;
  for (Emotion e : model.Emotions()) {
    for (int k = 0; k < options.per_class; ++k, ++index) {
      const int s = k % options.subjects;
      SynthSample sample;
      sample.subject = "synth" + Padded(s + 1, width);
      sample.emotion = e;
      sample.intensity = e == Emotion::kNeutral ? Intensity::kNone : intensities[static_cast<std::size_t>(k + k / options.subjects) % intensities.size()];
      sample.reference = options.reference;
      sample.gender = genders[static_cast<std::size_t>(s)];
      sample.id = sample.subject + "_" + std::string(Name(e)) + "_" + Padded(k + 1, 4);
      Random rng(Mix(~options.seed ^ Mix(index)));
      auto it = distributions.find({e, sample.gender, sample.intensity});
      if (it == distributions.end()) {
        it = distributions.emplace(std::make_tuple(e, sample.gender, sample.intensity), DistributionFor(model, e, sample.gender, sample.intensity, model_name)).first;
      }
      const FapDistribution& d = it->second;
      sample.faps = SampleFaps(d, rng, options.within_range);
      if (single) {
        sample.expressive = FaceAgainstMeanFace(neutrals[static_cast<std::size_t>(s)], mean_face, model.faps(), sample.faps);
        if (options.pose) sample.expressive = RandomPose(sample.expressive, rng);
        sample.expressive = AddNoise(sample.expressive, options.noise, rng);
        fn(sample);
        continue;
      }
      sample.neutral = neutrals[static_cast<std::size_t>(s)];
      sample.expressive = ApplyFaps(sample.neutral, model.faps(), sample.faps);
      if (options.pose) {
        sample.neutral = RandomPose(sample.neutral, rng);
        sample.expressive = RandomPose(sample.expressive, rng);
      }
      sample.neutral = AddNoise(sample.neutral, options.noise, rng);
      sample.expressive = AddNoise(sample.expressive, options.noise, rng);
      fn(sample);
    }
  }
}

namespace {
class SyntheticSampleSource : public SampleSource {
 public:
  SyntheticSampleSource(const Model& model, const NeutralFace& face, SynthOptions options, std::string name)
      : model_(model), face_(face), options_(std::move(options)), name_(std::move(name)) {}
  BatchSummary ForEach(const BatchOptions& batch, const std::function<void(const Sample&)>& fn) override {
    BatchSummary summary;
    Sample sample;
    GenerateSamples(model_, face_, options_, name_, [&](const SynthSample& s) {
      sample.ref.id = s.id;
      sample.ref.subject = s.subject;
      sample.ref.emotion = s.emotion;
      sample.ref.intensity = s.intensity;
      sample.ref.gender = s.gender;
      sample.ref.origin = name_;
      const bool own = s.reference == Reference::kOwnNeutral;
      sample.ref.neutral = own ? s.id + " (synthetic neutral)" : std::string();
      sample.neutral = own ? s.neutral : LandmarkSet{};
      sample.expressive = s.expressive;
      RunBatchItem(batch, summary, [&] {  // a bad sample (heavy noise can make a face degenerate) counts as failed
        fn(sample);
        return true;
      });
    });
    return summary;
  }

 private:
  const Model& model_;
  const NeutralFace& face_;
  SynthOptions options_;
  std::string name_;
};
}  // namespace

std::unique_ptr<SampleSource> SyntheticSamples(const Model& model, const NeutralFace& face, const SynthOptions& options, const std::string& model_name) {
  return std::make_unique<SyntheticSampleSource>(model, face, options, model_name);
}

std::size_t WriteSyntheticFapTable(const Model& model, const NeutralFace& face, const SynthOptions& options, const std::string& model_name,
                                   const std::string& path) {
  AtomicOutput out(path);
  FapTableWriter table(out.stream(), model.faps(), TableFormat::kCsv,
                       model.provenance.measurement.empty() ? std::string(kDefaultTableMeasurement) : model.provenance.measurement);
  std::size_t count = 0;
  GenerateSamples(model, face, options, model_name, [&](const SynthSample& s) {
    table.Write(FapRow{s.id, s.subject, s.emotion, s.intensity, s.gender, s.reference, s.faps});
    ++count;
  });
  out.Commit();
  return count;
}

namespace {
constexpr const char* kSynthInfo = "synth-info.txt";
constexpr const char* kSynthInfoStart = "Synthetic dataset made by `fapbayes synth`";
}  // namespace

std::string SyntheticDatasetProblem(const std::string& out_dir, bool replace) {
  std::error_code ec;
  const fs::path target(FollowLinks(out_dir));
  const auto status = fs::status(target, ec);
  if (!fs::exists(status)) return "";
  if (!fs::is_directory(status)) return "is a file; expected a folder for the dataset";
  // Replacing the folder the process (or its shell) stands in would leave them in a deleted folder.
  const fs::path here = fs::current_path(ec), there = fs::canonical(target, ec);
  if (!ec) {
    const auto rel = here.lexically_relative(there);
    if (!rel.empty() && *rel.begin() != ".." && !fs::is_empty(target, ec)) return "holds the current folder; expected a folder elsewhere";
  }
  if (fs::is_empty(target, ec)) return "";
  if (!replace) return "exists and is not empty";
  std::ifstream info(target / kSynthInfo, std::ios::binary);
  std::string first;
  std::getline(info, first);
  if (first.rfind(kSynthInfoStart, 0) != 0) return "is not a dataset made by fapbayes synth (it has no synth-info.txt of synth's): it is never replaced";
  return "";
}

std::size_t WriteSyntheticDataset(const Model& model, const NeutralFace& face, const SynthOptions& options,
                                  const std::string& model_name, const std::string& out_dir, bool replace) {
  if (options.format == SynthFormat::kFapCsv) throw std::invalid_argument("WriteSyntheticDataset: a FAP table is a file: WriteSyntheticFapTable");
  const std::string problem = SyntheticDatasetProblem(out_dir, replace);
  if (!problem.empty()) throw InputError(out_dir, problem + (replace ? "" : " (it is not replaced unless asked)"));
  const fs::path target(FollowLinks(out_dir));
  std::error_code ec;
  const fs::path parent = target.has_parent_path() ? target.parent_path() : fs::path(".");
  fs::create_directories(parent, ec);
  const TemporaryPath guard(TemporaryPathBeside(target.string()));
  const fs::path temp(guard.path());
  if (!fs::create_directories(temp, ec)) throw InputError(out_dir, "cannot create the output folder: " + ec.message());

  std::size_t count = 0;
  const auto write_file = [&](const fs::path& path, const std::string& text) {
    std::ofstream out(path, std::ios::binary);
    out << text;
    if (!out) throw InputError(path.string(), "write error (disk full?)");
  };
  std::ofstream list(temp / kSyntheticManifest, std::ios::binary);
  list << "subject,emotion,intensity,gender,neutral,expressive,id\n";
  const std::string ext = options.format == SynthFormat::kCkplus ? ".txt" : options.format == SynthFormat::kPts ? ".pts" : ".fp";
  const auto format = [&](const LandmarkSet& s) {
    return options.format == SynthFormat::kCkplus ? FormatCkplus(s) : options.format == SynthFormat::kPts ? FormatPts(s) : FormatFpFile(s);
  };
  GenerateSamples(model, face, options, model_name, [&](const SynthSample& s) {
    ++count;
    const fs::path dir = fs::path("landmarks") / s.subject;
    fs::create_directories(temp / dir);
    const fs::path n = dir / (s.id + "_neutral" + ext), e = dir / (s.id + "_expressive" + ext);
    const bool has_neutral = s.reference == Reference::kOwnNeutral;
    if (has_neutral) write_file(temp / n, format(s.neutral));
    write_file(temp / e, format(s.expressive));
    list << s.subject << ',' << Name(s.emotion) << ',' << Name(s.intensity) << ',' << Name(s.gender) << ','
         << (has_neutral ? CsvField(n.generic_string()) : std::string()) << ',' << CsvField(e.generic_string()) << ',' << s.id << '\n';
  });
  list.close();
  if (!list) throw InputError(out_dir, "write error (disk full?); nothing was written");
  std::string info = std::string(kSynthInfoStart) + " (not real faces).\n";
  info += "model: " + model_name + " (source: " + model.provenance.source + ")\n";
  info += "samples: " + std::to_string(count) + ", per class: " + std::to_string(options.per_class) + ", subjects: " +
          std::to_string(options.subjects) + "\n";
  info += "reference: " + std::string(Name(options.reference)) + "\n";
  info += "seed: " + std::to_string(options.seed) + ", noise: " + FormatNumber(options.noise) + " px, pose: " + (options.pose ? "yes" : "no") +
          ", within range: " + (options.within_range ? "yes" : "no") + ", face size: " + FormatNumber(options.face_size) + " px\n";
  write_file(temp / kSynthInfo, info);
  MoveFolderIntoPlace(temp.string(), out_dir, replace);
  return count;
}

}  // namespace fapbayes

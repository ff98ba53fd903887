#include "inputs.hpp"

#include <algorithm>
#include <filesystem>
#include <memory>
#include <mutex>
#include <set>

#include "core/error.hpp"
#include "core/labels.hpp"
#include "core/output.hpp"
#include "core/text.hpp"
#include "landmarks/landmark_io.hpp"
#include "args.hpp"

namespace fapbayes::cli {

void AddDatasetOptions(po::options_description& options, bool pairs) {
  options.add_options()
      ("dataset", po::value<std::string>(), "a CK+ root directory, a manifest CSV (subject,emotion,intensity,gender,neutral,expressive) or, where FAPs are read, a FAP table from extract");
  if (pairs) {
    options.add_options()
      ("neutral", po::value<std::string>(), "neutral landmark file of a single pair (path, or path#k for the k-th set of a file)")
      ("expressive", po::value<std::string>(), "expressive landmark file of the pair; alone (no neutral), measured against the mean neutral face")
      ("neutral-image", po::value<std::string>(), "a photograph of the neutral face (instead of --neutral; its largest face is used)")
      ("image", po::value<std::string>(), "a photograph of the expression (instead of --expressive; alone: against the mean neutral face)")
      ("id", po::value<std::string>()->default_value("pair"), "with a pair: its id")
      ("subject", po::value<std::string>()->default_value("unknown"), "with a pair: its subject")
      ("emotion", po::value<std::string>()->default_value(""), "with a pair: its true emotion, if known");
  }
  options.add_options()
      ("predictor", po::value<std::string>()->default_value(kDefaultPredictorPath), "with photographs: dlib's 68-point shape predictor")
      ("upsample", po::value<int>()->default_value(1), "with photographs: upsample this many times to find small faces")
      ("intensity", po::value<std::string>()->default_value(""), pairs ? "mild, strong or none (neutral): of the pair, or of every sample (replaces the dataset's labels)"
                                                                       : "mild, strong or none (neutral): of every sample (replaces the dataset's labels)")
      ("gender", po::value<std::string>()->default_value(""), pairs ? "female or male: of the pair, or of every sample (replaces the dataset's labels)"
                                                                    : "female or male: of every sample (replaces the dataset's labels)")
      ("measurement", po::value<std::string>()->default_value("ckplus-reference"), "FAP measurement of landmark data: ckplus-reference, no-rigid or raw")
      ("strict", "stop at the first bad sample")
      ("threads", po::value<int>()->default_value(0), "threads reading landmark files (0 = every core); results keep the dataset's order");
}

std::vector<std::string> Shard(const std::vector<std::string>& items, const std::string& spec) {
  const auto slash = spec.find('/');
  int k = 0, n = 0;
  std::size_t used_k = 0, used_n = 0;
  try {
    if (slash != std::string::npos) {
      k = std::stoi(spec.substr(0, slash), &used_k);
      n = std::stoi(spec.substr(slash + 1), &used_n);
    }
  } catch (const std::exception&) {
    used_k = 0;
  }
  if (slash == std::string::npos || used_k != slash || used_n != spec.size() - slash - 1 || n < 1 || k < 1 || k > n) {
    throw UsageError("--shard must be k/N with 1 <= k <= N, found \"" + spec + "\"");
  }
  std::vector<std::string> out;
  for (std::size_t i = static_cast<std::size_t>(k - 1); i < items.size(); i += static_cast<std::size_t>(n)) out.push_back(items[i]);
  return out;
}

DetectOptions DetectOptionsFrom(const po::variables_map& vm) {
  DetectOptions o;
  o.predictor = vm["predictor"].as<std::string>();
  o.upsample = vm["upsample"].as<int>();
  RequireFlag(o.upsample >= 0 && o.upsample <= 3, "--upsample", "0, 1, 2 or 3");
  return o;
}

namespace {
// Photographs named in a pair or a manifest are read through dlib's detector
// and predictor, loaded on first use.
ImageLandmarker ImagesFrom(const po::variables_map& vm) {
  DetectOptions o = DetectOptionsFrom(vm);
  auto landmarker = std::make_shared<std::unique_ptr<FaceLandmarker>>();
  auto once = std::make_shared<std::once_flag>();
  return [o, landmarker, once](const std::string& path) {
    std::call_once(*once, [&] { *landmarker = std::make_unique<FaceLandmarker>(o); });
    return (*landmarker)->LargestFace(path);
  };
}

std::string PairPath(const po::variables_map& vm, const char* landmarks, const char* image) {
  if (vm.count(landmarks) && vm.count(image)) throw UsageError(std::string("give --") + landmarks + " or --" + image + ", not both");
  return vm.count(landmarks) ? vm[landmarks].as<std::string>() : vm[image].as<std::string>();
}

// A photograph given where a dataset goes: say what it is and where photographs go.
void RefusePhotographAsDataset(const std::string& path) {
  if (IsImagePath(path)) {
    throw UsageError(path + " is a photograph, not a dataset: give it with --image (its largest face, against the mean neutral face; "
                            "--neutral-image for a neutral photo of the same person), or classify every face with --images");
  }
}

std::unique_ptr<DatasetReader> OpenDatasetReader(const po::variables_map& vm) {
  const bool pair = vm.count("neutral") || vm.count("expressive") || vm.count("neutral-image") || vm.count("image");
  if (pair && vm.count("dataset")) throw UsageError("give either a dataset or --neutral and --expressive (or --expressive alone), not both");
  if (!pair) {
    if (!vm.count("dataset")) throw UsageError("expected a dataset (CK+ root or manifest), --neutral A --expressive B, or --expressive B alone");
    RefusePhotographAsDataset(vm["dataset"].as<std::string>());
    CheckReadableInput(vm["dataset"].as<std::string>());
    return DatasetReader::Open(vm["dataset"].as<std::string>());
  }
  // A neutral frame alone is not a sample; an expressive one alone is (measured against the mean face).
  if (!vm.count("expressive") && !vm.count("image")) throw UsageError("--neutral (or --neutral-image) needs --expressive (or --image)");
  SampleRef ref;
  ref.id = vm["id"].as<std::string>();
  ref.subject = vm["subject"].as<std::string>();
  const std::string emotion = vm["emotion"].as<std::string>();
  if (!IsUnknownLabel(emotion)) {
    ref.emotion = ParseEmotion(emotion);
    if (!ref.emotion) throw UsageError("unknown --emotion \"" + emotion + "\": expected one of " + EmotionNameList());
  }
  const auto intensity = ParseIntensity(vm["intensity"].as<std::string>());
  if (!intensity) throw UsageError("unknown --intensity \"" + vm["intensity"].as<std::string>() + "\": expected mild, strong or none");
  ref.intensity = *intensity;
  const auto gender = ParseGender(vm["gender"].as<std::string>());
  if (!gender) throw UsageError("unknown --gender \"" + vm["gender"].as<std::string>() + "\": expected female or male");
  ref.gender = *gender;
  if (vm.count("neutral") || vm.count("neutral-image")) ref.neutral = PairPath(vm, "neutral", "neutral-image");
  ref.expressive = PairPath(vm, "expressive", "image");
  return DatasetReader::FromPair(ref);
}
}  // namespace

std::unique_ptr<DatasetReader> OpenDataset(const po::variables_map& vm) {
  auto reader = OpenDatasetReader(vm);
  reader->SetImageLandmarker(ImagesFrom(vm));
  return reader;
}

std::unique_ptr<FapSource> OpenFapSource(const po::variables_map& vm, const MeasureOptions& measurement, bool keep_unlabelled) {
  if (vm.count("neutral") || vm.count("expressive") || vm.count("neutral-image") || vm.count("image")) {
    return FapSource::FromDataset(OpenDataset(vm), measurement);
  }
  if (!vm.count("dataset")) throw UsageError("expected a dataset (CK+ root, manifest or FAP table) or --neutral A --expressive B");
  return OpenFapSourceAt(vm["dataset"].as<std::string>(), vm, measurement, keep_unlabelled);
}

std::unique_ptr<FapSource> OpenFapSourceAt(const std::string& path, const po::variables_map& vm, const MeasureOptions& measurement, bool keep_unlabelled) {
  RefusePhotographAsDataset(path);
  auto source = FapSource::Open(path, measurement, ImagesFrom(vm), MeanFaceReference(), keep_unlabelled);
  std::optional<Gender> gender;
  std::optional<Intensity> intensity;
  if (!vm["gender"].as<std::string>().empty()) {
    gender = ParseGender(vm["gender"].as<std::string>());
    if (!gender) throw UsageError("unknown --gender \"" + vm["gender"].as<std::string>() + "\": expected female, male or unknown");
  }
  if (!vm["intensity"].as<std::string>().empty()) {
    intensity = ParseIntensity(vm["intensity"].as<std::string>());
    if (!intensity) throw UsageError("unknown --intensity \"" + vm["intensity"].as<std::string>() + "\": expected mild, strong, none or unknown");
  }
  source->OverrideLabels(gender, intensity);
  return source;
}

void CheckTableMeasurement(const FapSource& source, const std::string& measurement, const std::string& input) {
  const std::string rows = source.measurement().empty() ? std::string(kDefaultTableMeasurement) : source.measurement();
  if (rows == measurement) return;
  throw InputError(input, "its FAPs were measured with " + rows + (source.measurement().empty() ? " (a FAP table without a measurement column)" : "") +
                              ", the model with " + measurement + ": FAPs of two measurements do not compare (train a model on this table, or extract the FAPs again with the model's measurement)");
}

std::vector<std::string> ImageList(const std::vector<std::string>& args, std::istream& in) {
  std::vector<std::string> images;
  const auto add = [&](const std::string& path) {
    if (!IsDirectory(path)) {
      images.push_back(path);
      return;
    }
    std::vector<std::string> found;  // the folder's photographs, in name order (not its subfolders)
    std::error_code ec;
    for (std::filesystem::directory_iterator it(path, ec), end; !ec && it != end; it.increment(ec)) {
      if (it->is_regular_file(ec) && IsImagePath(it->path().string())) found.push_back(it->path().string());
    }
    std::sort(found.begin(), found.end());
    if (found.empty()) throw InputError(path, "expected photographs (.jpg, .jpeg, .png, .bmp) in this folder, found none");
    images.insert(images.end(), found.begin(), found.end());
  };
  for (const auto& a : args) {
    if (a != "-") {
      add(a);
      continue;
    }
    std::string line;
    while (std::getline(in, line)) {
      if (!Trim(line).empty()) add(std::string(Trim(line)));
    }
  }
  return images;
}

std::vector<std::string> UniqueStems(const std::vector<std::string>& images, const std::set<std::string>& reserved) {
  std::vector<std::string> stems(images.size());
  std::set<std::string> used = reserved;
  for (std::size_t i = 0; i < images.size(); ++i) {
    const std::string stem = std::filesystem::path(images[i]).stem().string();
    std::string name = stem;
    for (int k = 2; !used.insert(name).second; ++k) name = stem + "-" + std::to_string(k);
    stems[i] = name;
  }
  return stems;
}

}  // namespace fapbayes::cli

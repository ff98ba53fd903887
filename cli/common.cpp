#include "common.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <cstdio>
#include <ctime>
#include <iostream>

#include <memory>
#include <mutex>
#include <set>

#include "core/labels.hpp"
#include "core/output.hpp"
#include "core/text.hpp"
#include "detect/detect.hpp"
#include "landmarks/landmark_io.hpp"
#include "model/model_io.hpp"
#include <filesystem>

namespace fapbayes::cli {

namespace {
// Options whose values are never paths (a file of that name must not count as an input).
bool NamesNoPath(const std::string& option) {
  static const std::set<std::string> names = {"format", "classes", "gender", "intensity", "reference", "priors", "variance", "covariance", "measurement",
                                              "action", "faces", "shard", "name", "note", "notes", "source", "id", "subject", "emotion", "keys"};
  return names.count(option) > 0;
}
bool IsOutputOption(const std::string& option) {
  static const std::set<std::string> names = {"output", "json", "csv", "plot", "plot-calibration", "folds-out", "landmarks", "events", "out", "out-dir", "draw"};
  return names.count(option) > 0;
}
}  // namespace

void CheckOutputsAgainstInputs(const po::variables_map& vm) {
  std::vector<std::pair<std::string, std::string>> outputs, inputs;  // option, path
  for (const auto& [name, value] : vm) {
    if (NamesNoPath(name)) continue;
    std::vector<std::string> paths;
    if (const auto* one = boost::any_cast<std::string>(&value.value())) paths.push_back(*one);
    if (const auto* many = boost::any_cast<std::vector<std::string>>(&value.value())) paths = *many;
    for (const std::string& path : paths) {
      if (!path.empty()) (IsOutputOption(name) ? outputs : inputs).emplace_back(name, path);
    }
  }
  for (const auto& [flag, output] : outputs) {
    for (const auto& input : inputs) {
      const std::string problem = OutputOverlap(output, input.second);
      if (!problem.empty()) throw UsageError("--" + flag + " " + output + " " + problem + ": writing it would destroy it; choose another output");
    }
  }
  for (std::size_t a = 0; a < outputs.size(); ++a) {
    for (std::size_t b = a + 1; b < outputs.size(); ++b) {
      const std::string problem = OutputsOverlap(outputs[a].second, outputs[b].second);
      if (!problem.empty()) {
        throw UsageError("--" + outputs[a].first + " " + outputs[a].second + " and --" + outputs[b].first + " " + outputs[b].second + " " + problem +
                         ": one would replace the other; give each output its own name");
      }
    }
  }
}

bool ParseArgs(const Args& args, const po::options_description& options, const po::positional_options_description& positional,
               po::variables_map& vm, std::ostream& out, const std::string& usage, bool output_is_folder) {
  // Exact option names only: a guessed abbreviation (--mod for --model) would change meaning when an option is added.
  const int style = po::command_line_style::default_style & ~po::command_line_style::allow_guessing;
  // Positional arguments have names inside (--dataset, --inputs, ...), not documented as options: typed, they are refused.
  std::set<std::string> positional_names;
  for (unsigned k = 0; k < std::min(positional.max_total_count(), 16u); ++k) positional_names.insert(positional.name_for_position(k));
  for (const std::string& a : args) {
    if (a == "--") break;
    if (a.rfind("--", 0) != 0) continue;
    const std::string name = a.substr(2, a.find('=') == std::string::npos ? std::string::npos : a.find('=') - 2);
    if (positional_names.count(name)) throw UsageError("unrecognised option '" + a + "': the " + name + " is given as a plain argument, without --" + name);
  }
  po::store(po::command_line_parser(args).options(options).positional(positional).style(style).run(), vm);
  if (vm.count("help")) {
    // Positional arguments are in the usage lines, not listed as --options.
    po::options_description visible("options", 110, 50);
    for (const auto& option : options.options()) {
      if (!positional_names.count(option->long_name())) visible.add(option);
    }
    out << usage << "\n\n" << visible << "\n";
    return true;
  }
  po::notify(vm);
  // Every output file is checked before any work: a folder, a missing folder or no permission is a usage error.
  for (const char* flag : {"output", "json", "csv", "plot", "plot-calibration", "folds-out", "landmarks", "events"}) {
    if (!vm.count(flag) || (output_is_folder && std::string(flag) == "output")) continue;
    const std::string path = vm[flag].as<std::string>();
    const std::string problem = OutputFileProblem(path);
    if (!problem.empty()) throw UsageError("--" + std::string(flag) + ": cannot write " + path + ": " + problem);
  }
  CheckOutputsAgainstInputs(vm);
  return false;
}

void PrepareOutputFolder(const std::string& flag, const std::string& dir, bool force, const std::function<bool(const std::string&)>& previous_run) {
  namespace fs = std::filesystem;
  const std::string problem = OutputFolderProblem(dir);
  if (!problem.empty()) throw UsageError(flag + ": cannot write " + dir + ": " + problem);
  std::error_code ec;
  if (fs::is_directory(dir, ec) && !fs::is_empty(dir, ec)) {
    if (!force) throw UsageError(flag + " " + dir + " is not empty: choose another folder, or --force to replace the previous run's files");
    std::vector<fs::path> stale;
    for (const auto& e : fs::directory_iterator(dir, ec)) {
      if (e.is_regular_file() && previous_run(e.path().filename().string())) stale.push_back(e.path());
    }
    for (const auto& f : stale) fs::remove(f, ec);
  }
  fs::create_directories(dir, ec);
  if (!fs::is_directory(dir, ec)) throw UsageError(flag + ": cannot create the folder " + dir);
}

bool ParseDatasetArgs(const Args& args, const po::options_description& options, po::variables_map& vm, std::ostream& out, const std::string& usage) {
  po::positional_options_description positional;
  positional.add("dataset", 1);
  if (ParseArgs(args, options, positional, vm, out, usage)) return true;
  if (vm["threads"].as<int>() < 0) throw UsageError("--threads: expected 0 (every core) or a positive number, found " + std::to_string(vm["threads"].as<int>()));
  return false;
}

Progress::Progress(std::ostream& err, std::string label, std::string unit, std::size_t total)
    : err_(err), label_(std::move(label)), unit_(std::move(unit)), total_(total), enabled_(&err == &std::cerr && ::isatty(2) == 1),
      start_(std::chrono::steady_clock::now()), last_(start_) {}

Progress::~Progress() { Clear(); }

void Progress::Clear() {
  if (shown_) err_ << "\r\033[K" << std::flush;
  shown_ = false;
}

void Progress::Update(std::size_t done) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (shown_ && now - last_ < std::chrono::milliseconds(200)) return;
  if (!shown_ && now - start_ < std::chrono::milliseconds(200)) return;  // short runs show nothing
  last_ = now;
  shown_ = true;
  const double seconds = std::chrono::duration<double>(now - start_).count();
  char rate[32];
  std::snprintf(rate, sizeof rate, ", %.0f/s", seconds > 0 ? static_cast<double>(done) / seconds : 0.0);
  err_ << "\r\033[K" << label_ << ": " << (total_ ? std::to_string(done) + " of " + Counted(total_, unit_) : Counted(done, unit_)) << rate << std::flush;
}

BatchOptions ReportingBatchOptions(const std::string& command, const po::variables_map& vm, std::ostream& err, Progress& progress) {
  BatchOptions options;
  options.strict = vm.count("strict") > 0;
  options.threads = vm["threads"].as<int>();
  options.on_error = [&err, &progress, command](const InputError& e) {
    progress.Clear();
    err << "fapbayes " << command << ": " << e.what() << "\n";
  };
  options.on_progress = [&progress](std::size_t done) { progress.Update(done); };
  return options;
}

int FinishBatch(const std::string& command, const BatchSummary& summary, std::ostream& err) {
  if (summary.skipped > 0) {
    err << "fapbayes " << command << ": skipped " << Counted(summary.skipped, "entry", "entries");
    if (!summary.skip_reasons.empty()) err << " (e.g. " << summary.skip_reasons.front() << ")";
    err << "\n";
  }
  if (summary.failed > 0) {
    err << "fapbayes " << command << ": " << summary.failed << " of " << Counted(summary.failed + summary.processed, "sample") << " failed (see above)\n";
    return 1;
  }
  return 0;
}

ClassifierOptions ClassifierOptionsFrom(const po::variables_map& vm) {
  ClassifierOptions o;
  try {
    o = ParseClassifierOptions("", vm["priors"].as<std::string>(), vm["var-smoothing"].as<double>(), vm["variance"].as<std::string>());
  } catch (const SettingError& e) {
    std::string flag = e.setting;
    std::replace(flag.begin(), flag.end(), '_', '-');
    throw UsageError("--" + flag + ": " + e.what());
  }
  const auto covariances = CovariancesFrom(vm);
  if (covariances.size() > 1) throw UsageError("--covariance takes one of shared or diagonal here, found a list");
  if (!covariances.empty()) o.covariance = covariances.front();
  return o;
}

std::vector<Covariance> CovariancesFrom(const po::variables_map& vm) {
  std::vector<Covariance> out;
  if (!vm.count("covariance")) return out;
  const std::string text = vm["covariance"].as<std::string>();
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    const auto c = ParseCovariance(Trim(std::string_view(text).substr(start, comma - start)));
    if (!c) throw UsageError("unknown --covariance \"" + text + "\": expected shared or diagonal (evaluate: a comma-separated list)");
    if (std::find(out.begin(), out.end(), *c) != out.end()) throw UsageError("--covariance names " + std::string(Name(*c)) + " twice");
    out.push_back(*c);
    start = comma + 1;
  }
  return out;
}

void AddClassifierOptions(po::options_description& options) {
  options.add_options()
      ("priors", po::value<std::string>()->default_value("uniform"), "class priors: uniform or trained (the model's training counts)")
      ("variance", po::value<std::string>()->default_value("sample"), "sample (the model's sd^2) or ml (m2/n, as scikit-learn)")
      ("var-smoothing", po::value<double>()->default_value(1e-9, "1e-9"), "variance floor: this times the largest pooled FAP variance")
      ("covariance", po::value<std::string>(), "shared (one covariance per intensity; the default for models with scatter matrices) or diagonal (naive Bayes, the paper's)");
}

void NoteGenderFallback(const std::string& command, const po::variables_map& vm, const Model& model, const std::string& where, std::ostream& err) {
  const auto gender = ParseGender(vm["gender"].as<std::string>());
  if (gender && *gender != Gender::kUnknown && !model.HasGender(ToCellGender(*gender))) {
    err << "fapbayes " << command << ": note: " << where << " has no " << Name(*gender) << " cells: its mixt cells are used\n";
  }
}

void CheckRequestedLabels(const std::string& command, const po::variables_map& vm, const Model& model, const std::string& where, std::ostream& err) {
  NoteGenderFallback(command, vm, model, where, err);
  const auto intensity = ParseIntensity(vm["intensity"].as<std::string>());
  if (intensity && *intensity != Intensity::kUnknown && !model.HasIntensity(*intensity)) {
    throw InputError(where, *intensity == Intensity::kNone ? "the model has no neutral class (intensity none): it cannot classify --intensity none"
                                                           : "the model has no " + std::string(Name(*intensity)) + " cells: it cannot classify --intensity " +
                                                                 std::string(Name(*intensity)));
  }
}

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
  RefusePhotographAsDataset(vm["dataset"].as<std::string>());
  auto source = FapSource::Open(vm["dataset"].as<std::string>(), measurement, ImagesFrom(vm), MeanFaceReference(), keep_unlabelled);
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

std::string UnpredictableLabelsWarning(const std::string& command, const std::map<Emotion, std::size_t>& unknown) {
  if (unknown.empty()) return "";
  std::size_t n = 0;
  std::string which;
  for (const auto& [e, count] : unknown) {
    n += count;
    which += (which.empty() ? "" : ", ") + std::string(Name(e)) + " " + std::to_string(count);
  }
  return "fapbayes " + command + ": warning: " + Counted(n, "labelled sample") + " (" + which + ") have an emotion the model cannot predict: they count as wrong in the accuracy\n";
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

ModelsByReference LoadModels(const po::variables_map& vm, const std::vector<Reference>& defaults, const std::vector<Reference>& needed, bool six_classes) {
  return LoadModels(vm.count("model") ? vm["model"].as<std::vector<std::string>>() : std::vector<std::string>(), vm, defaults, needed, six_classes);
}

ModelsByReference LoadModels(std::vector<std::string> paths, const po::variables_map& vm, const std::vector<Reference>& defaults,
                             const std::vector<Reference>& needed, bool six_classes) {
  ModelsByReference out;
  const bool given = !paths.empty();
  if (!given) {
    for (Reference r : defaults) paths.push_back(DefaultModelPath(r));
  }
  for (const std::string& path : paths) {
    Model model = ReadModel(path);
    const Reference r = model.provenance.reference;
    if (out.models.count(r)) {
      throw UsageError("--model: " + path + " and " + out.names.at(r) + " are both of the " + std::string(Name(r)) +
                       " reference; give at most one model per reference");
    }
    if (six_classes) model = WithoutEmotion(model, Emotion::kNeutral);
    out.names[r] = path;
    out.models.emplace(r, std::move(model));
  }
  // A sample kind that no given model was measured for: an error naming both, before any work.
  for (Reference r : needed) {
    if (!out.models.count(r)) {
      const auto& [other, name] = *out.names.begin();
      throw InputError(name, "the model's statistics were measured against the " + std::string(Name(other)) + " reference, but these samples " +
                                 (r == Reference::kMeanNeutral ? "have no neutral frame (mean-neutral reference)" : "have a neutral frame (own-neutral reference)") +
                                 "; give a model of the " + std::string(Name(r)) + " reference");
    }
  }
  // The measurement: the models' (they must agree), unless asked for explicitly, which must then be theirs.
  const bool explicit_measurement = !vm["measurement"].defaulted();
  const std::string asked = vm["measurement"].as<std::string>();
  for (const auto& [r, model] : out.models) {
    const std::string& m = model.provenance.measurement;
    if (!m.empty()) {  // a model file's own field: its error names the file, not an option the user did not give
      try {
        MeasureOptionsByName(m);
      } catch (const UsageError&) {
        throw InputError(out.names.at(r), "provenance.measurement: expected a known FAP measurement (ckplus-reference, no-rigid or raw), found " + Quote(m));
      }
    }
    if (explicit_measurement) {
      try {  // an explicit --measurement that the model was not made with: a usage error
        CheckSameMeasurement(m, r, out.names.at(r), asked, r, "--measurement " + asked);
      } catch (const InputError& e) {
        throw UsageError(e.what());
      }
    } else if (!out.measurement.empty()) {
      CheckSameMeasurement(out.measurement, r, out.names.begin()->second, m, r, out.names.at(r));
    }
    if (out.measurement.empty()) out.measurement = m;
  }
  if (explicit_measurement || out.measurement.empty()) out.measurement = asked;
  return out;
}

}  // namespace fapbayes::cli

#include "model_options.hpp"

#include <algorithm>

#include "args.hpp"
#include "core/error.hpp"
#include "core/labels.hpp"
#include "core/text.hpp"
#include "model/model_io.hpp"
#include "measure/measure.hpp"

namespace fapbayes::cli {

ClassifierOptions ClassifierOptionsFrom(const po::variables_map& vm) {
  ClassifierOptions o;
  try {
    o = ParseClassifierOptions("", vm["priors"].as<std::string>(), vm["var-smoothing"].as<double>(), vm["variance"].as<std::string>(),
                               vm["rda-alpha"].as<double>());
  } catch (const SettingError& e) {
    std::string flag = e.setting;
    std::replace(flag.begin(), flag.end(), '_', '-');
    throw UsageError("--" + flag + ": " + e.what());
  }
  const auto covariances = CovariancesFrom(vm);
  if (covariances.size() > 1) throw UsageError("--covariance takes one of shared, diagonal or rda here, found a list");
  if (!covariances.empty()) o.covariance = covariances.front();
  if (!vm["rda-alpha"].defaulted() && std::find(covariances.begin(), covariances.end(), Covariance::kRda) == covariances.end()) {
    throw UsageError("--rda-alpha is the blend of --covariance rda; this run does not use it");
  }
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
    if (!c) throw UsageError("unknown --covariance \"" + text + "\": expected shared, diagonal or rda (evaluate: a comma-separated list)");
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
      ("covariance", po::value<std::string>(), "shared (one covariance per intensity; the default for models with scatter matrices), diagonal (naive Bayes, the paper's) or rda (a covariance per emotion shrunk toward the shared one)")
      ("rda-alpha", po::value<double>()->default_value(0.5, "0.5"), "--covariance rda: the weight of the shared covariance, in (0, 1] (1: the shared model)");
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

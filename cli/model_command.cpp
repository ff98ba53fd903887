// fapbayes model: import published statistics, show a model, merge models.
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>

#include "classify/shared_covariance.hpp"
#include "common.hpp"
#include "core/version.hpp"
#include "model/import.hpp"
#include "model/model_io.hpp"
#include "core/text.hpp"
#include "mpeg4/faps.hpp"

namespace fapbayes::cli {

namespace {
// Pooled correlations |r| >= threshold and the OAS shrinkage, per intensity.
void ShowCorrelations(const Model& model, double threshold, const std::string& where, std::ostream& out) {
  const SharedCovarianceBayes shared(model, {}, where);
  for (Intensity i : kCellIntensities) {
    if (!model.HasIntensity(i)) continue;
    if (!shared.UsableIntensity(i)) {
      out << "\n" << Name(i) << ": no cell of 2 or more samples: no pooled covariance\n";
      continue;
    }
    const PooledCovariance pooled = PoolCovariance(model, i, VarianceEstimate::kSample, where);
    const Eigen::VectorXd inv_sd = pooled.covariance.diagonal().cwiseSqrt().cwiseInverse();
    const Eigen::MatrixXd r = inv_sd.asDiagonal() * pooled.covariance * inv_sd.asDiagonal();
    char line[200];
    std::snprintf(line, sizeof line, "\n%s: pooled covariance of %s, %.0f samples, %.0f degrees of freedom; OAS shrinkage %.4f\n",
                  std::string(Name(i)).c_str(), Counted(pooled.cells.size(), "mixt cell").c_str(), pooled.samples, pooled.dof, shared.ShrinkageOf(i));
    out << line;
    int shown = 0;
    for (Eigen::Index a = 0; a < r.rows(); ++a) {
      for (Eigen::Index b = a + 1; b < r.cols(); ++b) {
        if (std::abs(r(a, b)) < threshold) continue;
        std::snprintf(line, sizeof line, "  r = %+.3f  %s ~ %s\n", r(a, b), FapColumnName(model.faps()[static_cast<std::size_t>(a)]).c_str(),
                      FapColumnName(model.faps()[static_cast<std::size_t>(b)]).c_str());
        out << line;
        ++shown;
      }
    }
    if (shown == 0) out << "  no pair of FAPs with |r| >= " << threshold << "\n";
  }
}

void Show(const Model& model, double threshold, const std::string& where, std::ostream& out) {
  out << "source:      " << model.provenance.source << "\ncreated:     " << model.provenance.created
      << "\nmeasurement: " << model.provenance.measurement << "\n";
  if (!model.provenance.notes.empty()) out << "notes:       " << model.provenance.notes << "\n";
  out << "FAPs:        " << model.num_faps() << "\ncells:       " << model.cells().size() << "\n";
  if (model.has_counts()) {
    out << "samples:    ";
    for (const auto& [key, n] : model.counts()) out << " " << Name(key.first) << "/" << Name(key.second) << "=" << n;
    out << "\n";
  }
  // Cells of fewer than 2 samples have no spread: the classifier leaves them out.
  std::string degenerate;
  for (const auto& [key, cell] : model.cells()) {
    if (model.CellCount(key) > 0 && model.CellCount(key) < 2) degenerate += (degenerate.empty() ? "" : ", ") + ToString(key);
  }
  if (!degenerate.empty()) out << "warning:     cells of fewer than 2 samples, left out by the classifier: " << degenerate << "\n";
  out << "covariance:  " << (model.has_scatter() ? "scatter matrices in every cell (shared covariance by default)" : "per-FAP statistics only (diagonal)") << "\n";
  if (model.has_scatter()) ShowCorrelations(model, threshold, where, out);
  out << "\nRange = variation range (paper eq. 1, bidirectional: [m - sd, m + sd]; eq. 2, unidirectional: clipped at 0).\n";
  for (const auto& [key, cell] : model.cells()) {
    out << "\n" << ToString(key) << "\n";
    char line[160];
    std::snprintf(line, sizeof line, "  %-28s %6s %10s %10s %22s\n", "FAP", "n", "mean", "sd", "range");
    out << line;
    for (std::size_t c = 0; c < cell.size(); ++c) {
      if (!cell[c]) continue;
      const FapStats& s = *cell[c];
      const FapInfo& fap = Fap(model.faps()[c]);
      const Range r = VariationRange(s.mean, s.sd, fap.unidirectional);
      char range[48];
      std::snprintf(range, sizeof range, "[%.1f, %.1f]", r.low, r.high);
      std::snprintf(line, sizeof line, "  %-28s %6s %10.1f %10.1f %22s\n", FapColumnName(fap.number).c_str(),
                    s.has_counts() ? std::to_string(static_cast<long long>(s.n)).c_str() : "-", s.mean, s.sd, range);
      out << line;
    }
  }
}
po::options_description Options() {
  po::options_description options("model options", 110, 50);
  options.add_options()("help,h", "show this help")
      ("action", po::value<std::string>(), "import, show or merge")
      ("inputs", po::value<std::vector<std::string>>()->multitoken(), "input files")
      ("output,o", po::value<std::string>(), "output model file (import, merge)")
      ("source", po::value<std::string>(), "import: provenance, what the statistics were made from")
      ("notes", po::value<std::string>()->default_value(""), "import: provenance notes")
      ("measurement", po::value<std::string>()->default_value("ckplus-reference"), "import: the FAP measurement the statistics were made with")
      ("reference", po::value<std::string>()->default_value("own-neutral"), "import of a ckplus-2 folder: own-neutral or mean-neutral")
      ("min-correlation", po::value<double>()->default_value(0.8, "0.8"), "show: list the pooled correlations at least this large in absolute value");
  return options;
}

// model import: published statistics (a CSV file) or a ckplus-2 folder, with their provenance.
Model Import(const po::variables_map& vm, const std::string& input) {
  const bool folder = std::filesystem::is_directory(input);
  const std::string reference = vm["reference"].as<std::string>();
  if (!folder && !vm["reference"].defaulted()) throw UsageError("--reference is for ckplus-2 folders; " + input + " is a file");
  const std::string name = std::filesystem::path(input).lexically_normal().filename().string();
  Provenance p{vm.count("source") ? vm["source"].as<std::string>()
                                  : folder ? name + "/cells.csv + " + name + "/scatter.csv, reference " + reference : name,
               Today(), MeasureOptionsByName(vm["measurement"].as<std::string>()).name, vm["notes"].as<std::string>()};
  return folder ? ImportCkplus2(input, reference, p) : ImportStatisticsCsv(input, p);
}

// model merge: two or more models of disjoint data, none of them given twice (the same statistics however stored).
Model Merge(const std::vector<std::string>& inputs, std::ostream& err) {
  // A file merged with itself would count its samples twice.
  // The same model however stored (a copy, re-indented, another order of keys): the same statistics when written again.
  std::vector<Model> models;
  std::vector<std::string> statistics;
  for (std::size_t k = 0; k < inputs.size(); ++k) {
    models.push_back(ReadModel(inputs[k]));
    Model bare = models.back();
    bare.provenance = Provenance{};
    bare.provenance.reference = models.back().provenance.reference;
    statistics.push_back(FormatModel(bare));
    for (std::size_t j = 0; j < k; ++j) {
      std::error_code ec;
      if (std::filesystem::equivalent(inputs[j], inputs[k], ec) || statistics[j] == statistics[k]) {
        throw UsageError(inputs[k] + " is the same model as " + inputs[j] + ": merging a model with itself would count its samples twice");
      }
    }
  }
  Model merged = models[0];
  std::string names = inputs[0];
  for (std::size_t k = 1; k < inputs.size(); ++k) {
    if (merged.has_scatter() != models[k].has_scatter()) {
      err << "fapbayes model merge: note: " << (merged.has_scatter() ? inputs[k] : names) << " has no scatter matrices: the merged model has none either,"
          << " so it is for the diagonal covariance only\n";
    }
    merged = MergeModels(merged, models[k], names, inputs[k]);
    names += (k + 1 == inputs.size() ? std::string(" and ") : std::string(", ")) + inputs[k];
  }
  if (inputs.size() > 2) merged.provenance.notes = "merged from " + names;
  merged.provenance.created = Today();
  return merged;
}
}  // namespace

int RunModel(const Args& args, std::ostream& out, std::ostream& err) {
  const po::options_description options = Options();
  po::positional_options_description positional;
  positional.add("action", 1).add("inputs", -1);
  po::variables_map vm;
  if (ParseArgs(args, options, positional, vm, out,
                "usage: fapbayes model import STATS.csv|CKPLUS2_DIR -o MODEL.json [--reference own-neutral] [--source TEXT] [--notes TEXT]\n"
                "       fapbayes model show MODEL.json\n"
                "       fapbayes model merge A.json B.json [C.json ...] -o MERGED.json\n\n"
                "import reads published statistics (emotion,intensity,gender,fap,name,unit,n,mean,sd or the paper's\n"
                "Table 2 layout row,faps,emotion,gender,intensity,mean,sd), or a folder of the ckplus-2 layout (cells.csv and\n"
                "scatter.csv: mild and strong cells with scatter matrices, for one --reference), and writes a model; show prints\n"
                "a model's cells with each FAP's variation range, and for models with scatter matrices the pooled correlations\n"
                "|r| >= --min-correlation and the OAS shrinkage per intensity; merge adds two or more models trained on disjoint data (exactly; a model given twice is refused).")) {
    return 0;
  }
  if (!vm.count("action")) throw UsageError("expected an action: import, show or merge");
  const std::string action = vm["action"].as<std::string>();
  const auto inputs = vm.count("inputs") ? vm["inputs"].as<std::vector<std::string>>() : std::vector<std::string>{};
  const auto need = [&](std::size_t n) {
    if (inputs.size() != n) throw UsageError(action + " expects " + std::to_string(n) + " input file(s), got " + std::to_string(inputs.size()));
  };
  const auto output = [&]() {
    if (!vm.count("output")) throw UsageError(action + " needs -o MODEL.json");
    return vm["output"].as<std::string>();
  };
  // Options of another action would change nothing: errors, not silently ignored.
  const auto only_for = [&](const char* flag, const std::string& for_action) {
    if (vm.count(flag) && !vm[flag].defaulted() && action != for_action) {
      throw UsageError(std::string("--") + flag + " is for model " + for_action + ", not model " + action);
    }
  };
  for (const char* flag : {"source", "notes", "measurement", "reference"}) only_for(flag, "import");
  only_for("min-correlation", "show");
  if (action == "show" && vm.count("output")) throw UsageError("model show prints to standard output; -o is for import and merge (fapbayes model show M > FILE)");
  if (action == "import") {
    need(1);
    const std::string path = output();
    WriteModel(Import(vm, inputs[0]), path);
    return 0;
  }
  if (action == "show") {
    need(1);
    const double threshold = vm["min-correlation"].as<double>();
    if (!(threshold >= 0 && threshold <= 1)) throw UsageError("--min-correlation must be between 0 and 1");
    Show(ReadModel(inputs[0]), threshold, inputs[0], out);
    return 0;
  }
  if (action == "merge") {
    if (inputs.size() < 2) throw UsageError("merge expects two or more models, got " + std::to_string(inputs.size()));
    const std::string path = output();
    WriteModel(Merge(inputs, err), path);
    return 0;
  }
  throw UsageError("unknown action \"" + action + "\": expected import, show or merge");
}

}  // namespace fapbayes::cli

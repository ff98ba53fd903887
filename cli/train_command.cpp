// fapbayes train: labelled data -> model.
#include <filesystem>
#include <optional>

#include <set>

#include "common.hpp"
#include "core/version.hpp"
#include "model/model_io.hpp"
#include "model/train.hpp"

namespace fapbayes::cli {

namespace {

po::options_description Options() {
  po::options_description options("train options", 110, 50);
  options.add_options()("help,h", "show this help");
  AddDatasetOptions(options, /*pairs=*/false);
  options.add_options()
      ("output,o", po::value<std::string>(), "the model file to write (JSON)")
      ("covariance", po::value<std::string>()->default_value("shared"),
       "shared: per-FAP statistics and scatter matrices, from the samples with every FAP (others are left out, counted); diagonal: per-FAP statistics only, from every available value")
      ("source", po::value<std::string>(), "provenance: what the data is (default: the input's name)")
      ("notes", po::value<std::string>()->default_value(""), "provenance notes");
  return options;
}

// A trained model's cells: one of fewer than 2 samples (no spread) is warned of, a model of only such cells refused, one emotion warned of.
void CheckCells(const Model& model, const std::string& input, std::ostream& err) {
  // Cells of fewer than 2 samples have no spread (the classifier leaves them out): warned of; a model of only such cells is refused.
  std::string degenerate;
  std::size_t usable = 0;
  for (const auto& [key, cell] : model.cells()) {
    if (model.CellCount(key) >= 2) {
      ++usable;
      continue;
    }
    err << "fapbayes train: warning: the cell " << ToString(key) << " has only " << model.CellCount(key)
        << " sample: too few for a spread; the classifier leaves it out\n";
    degenerate += (degenerate.empty() ? "" : ", ") + ToString(key);
  }
  if (usable == 0) {
    throw InputError(input, "no cell has 2 or more samples (" + degenerate + "): such a model could classify nothing; nothing was written");
  }
  std::set<Emotion> emotions;
  for (const auto& [key, cell] : model.cells()) {
    if (model.CellCount(key) >= 2) emotions.insert(key.emotion);
  }
  if (emotions.size() == 1) {
    err << "fapbayes train: warning: the model knows one emotion only (" << Name(*emotions.begin()) << "): it labels every sample "
        << Name(*emotions.begin()) << "\n";
  }
}

}  // namespace

int RunTrain(const Args& args, std::ostream& out, std::ostream& err) {
  const po::options_description options = Options();
  po::variables_map vm;
  if (ParseDatasetArgs(args, options, vm, out,
                "usage: fapbayes train DATASET|FAPS.csv -o MODEL.json\n\n"
                "Measures (or reads) the FAPs of labelled samples and writes a model with one cell per emotion x gender x\n"
                "intensity present, plus mixt cells pooling every gender (neutral samples: the neutral class, intensity none).\n"
                "Samples without a neutral frame are measured against the mean neutral face and make a mean-neutral model;\n"
                "the two kinds cannot be mixed. Samples without an emotion or an intensity are not used (counted). Exit status: 0 all good, 1 some samples failed, 2 usage error.")) {
    return 0;
  }
  if (!vm.count("output")) throw UsageError("train needs -o MODEL.json");
  const MeasureOptions measure = MeasureOptionsByName(vm["measurement"].as<std::string>());
  auto source = OpenFapSource(vm, measure);
  const std::string covariance = vm["covariance"].as<std::string>();
  const std::optional<Covariance> kind = ParseCovariance(covariance);
  if (!kind) throw UsageError("--covariance: expected shared or diagonal, found '" + covariance + "'");
  Trainer trainer(source->faps(), *kind == Covariance::kShared);
  std::size_t unusable = 0;
  std::optional<FapRow> first;  // the reference of the first sample is the model's; every other must agree
  Progress progress(err, "train");
  const BatchSummary summary = source->ForEach(ReportingBatchOptions("train", vm, err, progress), [&](const FapRow& row) {
    if (!first) first = row;
    if (row.reference != first->reference) {
      throw InputError("sample " + row.id, "measured against the " + std::string(Name(row.reference)) + " reference, the first sample (" + first->id +
                                               ") against the " + std::string(Name(first->reference)) + ": a model holds statistics of one reference");
    }
    if (!trainer.Add(row.emotion, row.gender, row.intensity, row.values)) ++unusable;
  });
  progress.Clear();  // the closing lines on a line of their own
  if (unusable > 0) err << "fapbayes train: " << unusable << " samples without an emotion or an intensity were not used\n";
  if (trainer.left_out() > 0) {
    err << "fapbayes train: " << Counted(trainer.left_out(), "sample") << " of " << trainer.left_out() + trainer.added()
        << (trainer.left_out() == 1 ? " lacks some FAPs and was" : " lack some FAPs and were")
        << " left out: the shared covariance needs complete samples (--covariance diagonal uses every available value)\n";
  }
  if (trainer.added() == 0) {
    throw InputError(vm.count("dataset") ? vm["dataset"].as<std::string>() : "input",
                     trainer.left_out() > 0 ? "every labelled sample lacks some FAPs: nothing to train the shared covariance on (--covariance diagonal uses every available value)"
                                            : "no labelled sample to train on");
  }
  const std::string input = vm.count("dataset") ? vm["dataset"].as<std::string>() : vm["expressive"].as<std::string>();
  Provenance p;
  p.source = vm.count("source") ? vm["source"].as<std::string>() : std::filesystem::path(input).filename().string();
  p.created = Today();
  p.measurement = source->measurement().empty() ? measure.name : source->measurement();
  p.notes = vm["notes"].as<std::string>();
  if (first) p.reference = first->reference;
  if (!p.notes.empty()) p.notes += "; ";
  p.notes += "trained by fapbayes on " + std::to_string(trainer.added()) + " samples";
  const Model model = trainer.Finish(p);
  CheckCells(model, input, err);
  WriteModel(model, vm["output"].as<std::string>());
  return FinishBatch("train", summary, err);
}

}  // namespace fapbayes::cli

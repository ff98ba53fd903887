// fapbayes model: import published statistics, show a model, merge models.
#include <cstdio>
#include <ctime>
#include <filesystem>

#include "common.hpp"
#include "model/import.hpp"
#include "model/model_io.hpp"
#include "mpeg4/faps.hpp"

namespace fapbayes::cli {

namespace {
void Show(const Model& model, std::ostream& out) {
  out << "source:      " << model.provenance.source << "\ncreated:     " << model.provenance.created
      << "\nmeasurement: " << model.provenance.measurement << "\n";
  if (!model.provenance.notes.empty()) out << "notes:       " << model.provenance.notes << "\n";
  out << "FAPs:        " << model.num_faps() << "\ncells:       " << model.cells().size() << "\n";
  if (model.has_counts()) {
    out << "samples:    ";
    for (const auto& [key, n] : model.counts()) out << " " << Name(key.first) << "/" << Name(key.second) << "=" << n;
    out << "\n";
  }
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
}  // namespace

int RunModel(const Args& args, std::ostream& out, std::ostream& /*err*/) {
  po::options_description options("model options", 110, 50);
  options.add_options()("help,h", "show this help")
      ("action", po::value<std::string>(), "import, show or merge")
      ("inputs", po::value<std::vector<std::string>>()->multitoken(), "input files")
      ("output,o", po::value<std::string>(), "output model file (import, merge)")
      ("source", po::value<std::string>(), "import: provenance, what the statistics were made from")
      ("notes", po::value<std::string>()->default_value(""), "import: provenance notes")
      ("measurement", po::value<std::string>()->default_value("ckplus-reference"), "import: the FAP measurement the statistics were made with");
  po::positional_options_description positional;
  positional.add("action", 1).add("inputs", -1);
  po::variables_map vm;
  if (ParseArgs(args, options, positional, vm, out,
                "usage: fapbayes model import STATS.csv -o MODEL.json [--source TEXT] [--notes TEXT]\n"
                "       fapbayes model show MODEL.json\n"
                "       fapbayes model merge A.json B.json -o C.json\n\n"
                "import reads published statistics (emotion,intensity,gender,fap,name,unit,n,mean,sd or the paper's\n"
                "Table 2 layout row,faps,emotion,gender,intensity,mean,sd) and writes a model; show prints a model's cells\n"
                "with each FAP's variation range; merge adds models trained on disjoint data (exactly).")) {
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
  if (action == "import") {
    need(1);
    const std::string path = output();
    Provenance p{vm.count("source") ? vm["source"].as<std::string>() : std::filesystem::path(inputs[0]).filename().string(), Today(),
                 MeasureOptionsByName(vm["measurement"].as<std::string>()).name, vm["notes"].as<std::string>()};
    WriteModel(ImportStatisticsCsv(inputs[0], p), path);
    return 0;
  }
  if (action == "show") {
    need(1);
    Show(ReadModel(inputs[0]), out);
    return 0;
  }
  if (action == "merge") {
    need(2);
    const std::string path = output();
    Model merged = MergeModels(ReadModel(inputs[0]), ReadModel(inputs[1]), inputs[0], inputs[1]);
    merged.provenance.created = Today();
    WriteModel(merged, path);
    return 0;
  }
  throw UsageError("unknown action \"" + action + "\": expected import, show or merge");
}

}  // namespace fapbayes::cli

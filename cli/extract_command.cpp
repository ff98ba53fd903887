// fapbayes extract: landmark pairs -> FAP table.
#include "common.hpp"
#include "core/output.hpp"
#include "measure/fap_source.hpp"

namespace fapbayes::cli {

int RunExtract(const Args& args, std::ostream& out, std::ostream& err) {
  po::options_description options("extract options", 110, 50);
  options.add_options()("help,h", "show this help");
  AddDatasetOptions(options);
  options.add_options()
      ("output,o", po::value<std::string>()->default_value("-"), "output file (written whole or not at all); - = stdout")
      ("format", po::value<std::string>()->default_value("csv"), "csv or jsonl")
      ("precision", po::value<int>()->default_value(kFapTablePrecision),
       "significant digits of the FAP values (1-17; 0 = enough to read back the same double)");
  po::variables_map vm;
  if (ParseDatasetArgs(args, options, vm, out,
                "usage: fapbayes extract DATASET [-o FILE] [--format csv|jsonl]\n"
                "       fapbayes extract --neutral A --expressive B [labels]\n\n"
                "Reads neutral/expressive landmark pairs (CK+ tree, manifest, or one pair; landmark files in CK+ txt, .pts,\n"
                "OpenFace CSV, imglab XML or MPEG-4 FP format) and writes one row per sample: id, subject, emotion,\n"
                "intensity, gender, reference (own-neutral, or mean-neutral for a sample without a neutral frame), then the 33 FAPs of the paper's Table 1 in FAPU (empty = unavailable).\n"
                "Exit status: 0 all good, 1 some samples failed (each reported on stderr), 2 usage error.")) {
    return 0;
  }
  const MeasureOptions measure = MeasureOptionsByName(vm["measurement"].as<std::string>());
  const TableFormat format = ForFlag("--format", [&] { return ParseTableFormat(vm["format"].as<std::string>()); });
  auto dataset = OpenDataset(vm);
  dataset->KeepUnlabelled(true);  // unlabelled sequences too (emotion empty), as classify reads them
  auto source = FapSource::FromDataset(std::move(dataset), measure);
  AtomicOutput output(vm["output"].as<std::string>(), &out);
  const int precision = vm["precision"].as<int>();
  if (precision < 0 || precision > 17) throw UsageError("--precision must be 0 to 17, found " + std::to_string(precision));
  FapTableWriter writer(output.stream(), measure.faps, format, measure.name, precision);  // a table of another measurement than the default says so
  Progress progress(err, "extract");
  const BatchSummary summary = source->ForEach(ReportingBatchOptions("extract", vm, err, progress),
                                               [&](const FapRow& row) {
                                                 writer.Write(row);
                                                 CheckWritten(output.stream(), output.path() == "-" ? "standard output" : output.path());
                                               });
  progress.Clear();  // the closing lines on a line of their own
  output.Commit();
  return FinishBatch("extract", summary, err);
}

}  // namespace fapbayes::cli

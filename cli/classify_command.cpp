// fapbayes classify: FAPs (or landmark pairs) -> emotions with posteriors.
#include <unistd.h>

#include <cstdio>
#include <iostream>

#include "classify/prediction_io.hpp"
#include "common.hpp"
#include "core/output.hpp"
#include "eval/classify_rows.hpp"
#include "eval/confusion.hpp"
#include "model/model_io.hpp"

namespace fapbayes::cli {

std::string AccuracyLine(const ConfusionMatrix& cm) {
  const Interval ci = WilsonInterval(cm.correct(), cm.total());
  char buf[200];
  std::snprintf(buf, sizeof buf, "accuracy: %.4f (%.0f of %.0f labelled samples correct; 95%% Wilson interval [%.4f, %.4f])", cm.Accuracy(),
                cm.correct(), cm.total(), ci.low, ci.high);
  std::string line = buf;
  line += "; per class correct/total:";
  for (const auto& info : Emotions()) {
    const double n = cm.counts().row(static_cast<int>(info.emotion)).sum();
    if (n == 0) continue;
    std::snprintf(buf, sizeof buf, " %s %.0f/%.0f", std::string(info.name).c_str(), cm.counts()(static_cast<int>(info.emotion), static_cast<int>(info.emotion)), n);
    line += buf;
  }
  return line;
}

int RunClassify(const Args& args, std::ostream& out, std::ostream& err) {
  po::options_description options("classify options", 110, 50);
  options.add_options()("help,h", "show this help");
  AddDatasetOptions(options);
  options.add_options()
      ("model", po::value<std::string>()->default_value(DefaultModelPath()), "the model (default: the shipped CK+ model)")
      ("format", po::value<std::string>(), "table (default on a terminal), csv (default otherwise) or jsonl")
      ("output,o", po::value<std::string>()->default_value("-"), "output file (written whole or not at all); - = stdout")
      ("precision", po::value<int>()->default_value(6), "significant digits of the posteriors in csv and jsonl (1-17; 0 = enough to read back the same double)");
  AddClassifierOptions(options);
  po::variables_map vm;
  if (ParseDatasetArgs(args, options, vm, out,
                "usage: fapbayes classify DATASET|FAPS.csv [--model M] [--gender g] [--intensity i] [--format f]\n"
                "       fapbayes classify --neutral A --expressive B [--model M]\n\n"
                "Classifies each sample as one of the six emotions with the Gaussian Bayes classifier (--covariance) and writes\n"
                "id, true emotion (if known), predicted emotion and intensity, and the posterior of each emotion. When\n"
                "labels are known, a last line gives the accuracy (on stdout for the table, on stderr for csv/jsonl).\n"
                "Exit status: 0 all good, 1 some samples failed (each reported on stderr), 2 usage error.")) {
    return 0;
  }
  const std::string model_path = vm["model"].as<std::string>();
  const std::string output_path = vm["output"].as<std::string>();
  const bool terminal = output_path == "-" && &out == &std::cout && ::isatty(1) == 1;
  const PredictionFormat format = ForFlag("--format", [&] { return ParsePredictionFormat(vm.count("format") ? vm["format"].as<std::string>() : terminal ? "table" : "csv"); });
  const ClassifierOptions classifier_options = ClassifierOptionsFrom(vm);
  const MeasureOptions measure = MeasureOptionsByName(vm["measurement"].as<std::string>());
  const Model model = ReadModel(model_path);
  CheckRequestedLabels(vm, model, model_path);
  const auto classifier = MakeClassifier(model, classifier_options, model_path);
  auto source = OpenFapSource(vm, measure);
  const ColumnSelection columns(source->faps(), model.faps(), vm.count("dataset") ? vm["dataset"].as<std::string>() : "input");

  AtomicOutput output(output_path, &out);
  const int precision = vm["precision"].as<int>();
  if (precision < 0 || precision > 17) throw UsageError("--precision must be 0 to 17, found " + std::to_string(precision));
  PredictionWriter writer(output.stream(), format, precision);
  ConfusionMatrix cm;
  Progress progress(err, "classify");
  // Rows are classified in blocks of 4,096 (the batch kernel), written in their order.
  std::vector<FapRow> block;
  std::size_t block_failed = 0;
  const auto flush = [&] {
    const RowPredictions predictions = ClassifyFapRows(*classifier, block, nullptr, &columns);
    for (std::size_t k = 0; k < block.size(); ++k) {
      if (!predictions.ok(k) && vm.count("strict")) throw InputError("sample " + block[k].id, predictions.error(k));
      if (!predictions.ok(k)) {
        err << "fapbayes classify: sample " << block[k].id << ": " << predictions.error(k) << "\n";
        ++block_failed;
        continue;
      }
      writer.Write(block[k].id, block[k].emotion, predictions.prediction(k));
      if (block[k].emotion) cm.Add(*block[k].emotion, predictions.prediction(k).emotion);
    }
    block.clear();
  };
  BatchSummary summary = source->ForEach(ReportingBatchOptions("classify", vm, err, progress), [&](const FapRow& row) {
    block.push_back(row);
    if (block.size() == 4096) flush();
  });
  flush();
  summary.failed += block_failed;
  summary.processed -= block_failed;
  if (cm.total() > 0) (format == PredictionFormat::kTable ? output.stream() : err) << AccuracyLine(cm) << "\n";
  output.Commit();
  return FinishBatch("classify", summary, err);
}

}  // namespace fapbayes::cli

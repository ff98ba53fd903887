// fapbayes evaluate: cross-validation by subject, confusion matrices, reports.
#include <algorithm>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "common.hpp"
#include "core/output.hpp"
#include "eval/report.hpp"
#include "model/model_io.hpp"
#include "plot/plot.hpp"
#include "synth/dataset_synth.hpp"

namespace fapbayes::cli {

namespace {
// The labelled rows to evaluate on, and how many inputs were skipped or failed.
struct Rows {
  std::vector<FapRow> rows;
  std::vector<int> faps;
  std::size_t skipped = 0, failed = 0;
};

Rows SyntheticRows(const po::variables_map& vm, const MeasureOptions& measure, std::ostream& err) {
  const std::string model_path = vm["synthetic"].as<std::string>();
  const Model model = ReadModel(model_path);
  SynthOptions o;
  o.per_class = vm["per-class"].as<int>();
  o.subjects = vm["subjects"].as<int>();
  o.seed = vm["seed"].as<std::uint64_t>();
  o.noise = vm["noise"].as<double>();
  RequireFlag(o.per_class >= 1, "--per-class", "at least 1");
  RequireFlag(o.subjects >= 1, "--subjects", "at least 1");
  RequireFlag(o.noise >= 0, "--noise", ">= 0 pixels");
  o.pose = vm.count("pose") > 0;
  o.reference = model.provenance.reference;  // single frames for a mean-neutral model
  Rows r;
  r.faps = measure.faps;
  const NeutralFace face = ReadNeutralFace(DefaultNeutralFacePath());
  // Measured through the one path of samples (FapSource::FromSamples); a mean-neutral sample against the mean face.
  const auto source = FapSource::FromSamples(SyntheticSamples(model, face, o, model_path), measure);
  BatchOptions batch;
  batch.on_error = [&err](const InputError& e) { err << "fapbayes evaluate: " << e.what() << "\n"; };  // heavy noise can make a face degenerate
  r.failed = source->ForEach(batch, [&](const FapRow& row) { r.rows.push_back(row); }).failed;
  return r;
}
po::options_description Options() {
  po::options_description options("evaluate options", 110, 50);
  options.add_options()("help,h", "show this help");
  AddDatasetOptions(options, /*pairs=*/false);
  options.add_options()
      ("folds", po::value<int>()->default_value(10), "k of k-fold cross-validation (grouped by subject, stratified by emotion)")
      ("loso", "leave one subject out instead of k folds")
      ("repeats", po::value<int>()->default_value(1), "repeated cross-validation: this many different fold plans")
      ("seed", po::value<std::uint64_t>()->default_value(1), "seed of the fold plans (and of --synthetic data)")
      ("folds-out", po::value<std::string>(), "write the fold of every sample (id,subject,fold) to this CSV")
      ("folds-in", po::value<std::string>(), "use the folds of this CSV (id,subject,fold), e.g. from another tool")
      ("model", po::value<std::string>(), "with --no-train: the fixed model to evaluate")
      ("no-train", "evaluate --model on every labelled sample instead of cross-validating")
      ("synthetic", po::value<std::string>(), "evaluate on synthetic data drawn from this model instead of a dataset")
      ("train", po::value<std::string>(), "cross-database: train on this dataset or FAP table (or take this model file, .json) and test on each --test, instead of cross-validating")
      ("test", po::value<std::vector<std::string>>()->composing(), "with --train: a dataset (or FAP table) to test on; several --test: one report each")
      ("per-class", po::value<int>()->default_value(50), "with --synthetic: samples per emotion")
      ("subjects", po::value<int>()->default_value(20), "with --synthetic: synthetic subjects")
      ("noise", po::value<double>()->default_value(0.0), "with --synthetic: landmark noise (pixels)")
      ("pose", "with --synthetic: a random head pose per frame")
      ("json", po::value<std::string>(), "write the report and every prediction as JSON")
      ("csv", po::value<std::string>(), "write the report's numbers and every prediction as CSV")
      ("plot", po::value<std::string>(), "draw the confusion matrix as a heat map (PNG; with several --covariance, one per covariance: F-shared.png, ...)")
      ("plot-calibration", po::value<std::string>(), "draw reliability diagrams of the posteriors (PNG)")
      ("classes", po::value<std::string>()->default_value("all"), "all, or six: leave the neutral class out (its samples and, with --no-train, the model's class), for comparisons with six-class results");
  AddClassifierOptions(options);
  return options;
}

// Flags that go together, and those that would change nothing (errors, not silently ignored).
void CheckFlags(const po::variables_map& vm) {
  if (vm.count("test") && !vm.count("train")) throw UsageError("--test goes with --train (the data to train on)");
  if (vm.count("train")) {
    if (!vm.count("test")) throw UsageError("--train needs at least one --test (the data to test on)");
    for (const char* flag : {"dataset", "synthetic", "no-train", "model", "loso", "folds-in", "folds-out"}) {
      const std::string what = std::string(flag) == "dataset" ? "a dataset" : "--" + std::string(flag);
      if (vm.count(flag)) throw UsageError(what + " does not go with --train: it trains on one dataset and tests on the others");
    }
    for (const char* flag : {"folds", "repeats", "per-class", "subjects", "noise", "seed"}) {
      if (!vm[flag].defaulted()) throw UsageError(std::string("--") + flag + " does not go with --train: nothing is drawn and there are no folds");
    }
    if (vm.count("pose")) throw UsageError("--pose is for --synthetic data; --train reads datasets");
    return;
  }
  const bool fixed = vm.count("no-train") > 0;
  if (fixed && !vm.count("model")) throw UsageError("--no-train needs --model M");
  if (!fixed && vm.count("model")) throw UsageError("--model is for --no-train; cross-validation trains its own models");
  RequireFlag(vm["folds"].as<int>() >= 2, "--folds", "at least 2");
  RequireFlag(vm["repeats"].as<int>() >= 1 && vm["repeats"].as<int>() <= 1000, "--repeats", "from 1 to 1000");
  if (fixed && vm.count("folds-out")) throw UsageError("--folds-out is for cross-validation; --no-train makes no folds");
  if (fixed && (vm.count("loso") || vm.count("folds-in") || !vm["repeats"].defaulted())) {
    throw UsageError(std::string(vm.count("loso") ? "--loso" : vm.count("folds-in") ? "--folds-in" : "--repeats") +
                     " is for cross-validation; --no-train makes no folds");
  }
  if (vm.count("synthetic") && vm.count("no-train") == 0 && vm.count("model")) throw UsageError("--model goes with --no-train, not with --synthetic");
  if (!vm["folds"].defaulted() && (vm.count("loso") || vm.count("folds-in") || fixed)) {
    throw UsageError(std::string("--folds goes with neither --loso, --folds-in nor --no-train, found --folds with ") +
                     (vm.count("loso") ? "--loso" : vm.count("folds-in") ? "--folds-in" : "--no-train"));
  }
  if (vm.count("folds-in") && (vm.count("loso") || vm["repeats"].as<int>() != 1)) {
    throw UsageError("--folds-in fixes the folds: it goes with neither --loso nor --repeats");
  }
  if (vm.count("synthetic") && (vm.count("dataset") || vm.count("neutral"))) throw UsageError("give a dataset or --synthetic, not both");
  // Options that would change nothing are errors, not silently ignored.
  if (!vm.count("synthetic")) {
    for (const char* flag : {"per-class", "subjects", "noise", "pose"}) {
      if (vm.count(flag) && !vm[flag].defaulted()) throw UsageError(std::string("--") + flag + " is for --synthetic data; this run reads a dataset");
    }
    if (fixed && !vm["seed"].defaulted()) throw UsageError("--seed draws fold plans or --synthetic data; --no-train on a dataset uses neither");
  }
  if (vm.count("loso") && vm["repeats"].as<int>() != 1) throw UsageError("--repeats draws other fold plans; --loso has only one, so every repeat would be the same");
}

// The labelled rows: synthetic or read (with --classes six, neutral left out, also from a fixed model), and a warning for
// labels a fixed model cannot predict.
// The labelled rows of a source (the unlabelled ones counted as skipped); `name` names it in the notes.
Rows LabelledRows(FapSource& source, const std::string& name, const po::variables_map& vm, Progress& progress, std::ostream& err) {
  Rows data;
  data.faps = source.faps();
  const BatchSummary summary = source.ForEach(ReportingBatchOptions("evaluate", vm, err, progress), [&](const FapRow& row) {
    if (row.emotion) {
      data.rows.push_back(row);
    } else {
      ++data.skipped;
    }
  });
  data.skipped += summary.skipped;
  data.failed = summary.failed;
  if (data.skipped > 0) err << "fapbayes evaluate: " << name << ": " << data.skipped << " inputs skipped (unlabelled, or left out by the dataset reader)\n";
  return data;
}

// With --classes six, the rows labelled neutral left out (said); true when they are.
bool SixClasses(const po::variables_map& vm, Rows& data, const std::string& name, std::ostream& err) {
  const std::string classes = vm["classes"].as<std::string>();
  if (classes != "all" && classes != "six") throw UsageError("--classes must be all or six, found \"" + classes + "\"");
  if (classes != "six") return false;
  const std::size_t before = data.rows.size();
  data.rows.erase(std::remove_if(data.rows.begin(), data.rows.end(), [](const FapRow& r) { return r.emotion == Emotion::kNeutral; }), data.rows.end());
  if (data.rows.size() < before) {
    err << "fapbayes evaluate: " << name << ": " << Counted(before - data.rows.size(), "sample") << " labelled neutral left out (--classes six)\n";
  }
  if (data.rows.empty()) throw InputError(name, "no labelled sample to evaluate");
  return true;
}

Rows ReadRows(const po::variables_map& vm, const MeasureOptions& measure, std::optional<ModelsByReference>& fixed_model, Progress& progress, std::ostream& err) {
  Rows data;
  const std::string name = vm.count("dataset") ? vm["dataset"].as<std::string>() : "input";
  if (vm.count("synthetic")) {
    data = SyntheticRows(vm, measure, err);
  } else {
    auto source = OpenFapSource(vm, measure);
    if (fixed_model) CheckTableMeasurement(*source, fixed_model->measurement, name);
    data = LabelledRows(*source, name, vm, progress, err);
  }
  if (SixClasses(vm, data, name, err) && fixed_model) {
    for (auto& [r, model] : fixed_model->models) model = WithoutEmotion(model, Emotion::kNeutral);
  }
  if (data.rows.empty()) throw InputError(name, "no labelled sample to evaluate");
  if (fixed_model) {  // a fixed model without some emotion of the data can never get those samples right: said
    std::set<Emotion> known;
    for (const auto& [r, model] : fixed_model->models) {
      for (Emotion e : model.Emotions()) known.insert(e);
    }
    std::map<Emotion, std::size_t> unknown;
    for (const FapRow& row : data.rows) {
      if (!known.count(*row.emotion)) ++unknown[*row.emotion];
    }
    err << UnpredictableLabelsWarning("evaluate", unknown);
  }
  return data;
}

// One evaluation (cross-validation, or the fixed model on every row); `method` names the protocol it ran.
EvalResult EvaluateOnce(const po::variables_map& vm, const Rows& data, const std::vector<std::string>& ids, const std::vector<std::string>& subjects,
                        const ClassifierOptions& options, const std::optional<ModelsByReference>& fixed_model, Progress& progress, std::ostream& err,
                        std::string& method) {
  const bool fixed = fixed_model.has_value();
  EvalResult result;
  if (fixed) {
    const std::string model_path = vm["model"].as<std::string>();
    const Model& model = fixed_model->models.begin()->second;
    CheckRequestedLabels("evaluate", vm, model, model_path, err);
    result = EvaluateModel(model, model_path, data.rows, ColumnSelection(data.faps, model.faps(), "the data"), options);
    method = "fixed model " + model_path + " on every labelled sample (no training)";
  } else {
    CvOptions cv;
    cv.folds = vm["folds"].as<int>();
    cv.leave_one_subject_out = vm.count("loso") > 0;
    cv.repeats = vm["repeats"].as<int>();
    cv.seed = vm["seed"].as<std::uint64_t>();
    cv.classifier = options;
    if (vm.count("folds-in")) {
      const FoldPlan plan = ReadFoldFile(vm["folds-in"].as<std::string>(), ids, subjects);
      cv.fixed_folds = plan.fold;
      cv.fixed_fold_count = plan.folds;
    }
    result = CrossValidate(data.rows, data.faps, cv, [&](int done, int) { progress.Update(static_cast<std::size_t>(done)); });
    // Fewer subjects than folds: the folds made were one subject each (the protocol run is named, not the one asked for).
    const std::size_t n_subjects = std::set<std::string>(subjects.begin(), subjects.end()).size();
    const bool fell_back = !vm.count("folds-in") && !cv.leave_one_subject_out && n_subjects < static_cast<std::size_t>(cv.folds);
    method = vm.count("folds-in")   ? "cross-validation on the folds of " + vm["folds-in"].as<std::string>()
             : cv.leave_one_subject_out ? "leave-one-subject-out cross-validation"
             : fell_back ? "leave-one-subject-out cross-validation (" + Counted(n_subjects, "subject") + ", fewer than the " + std::to_string(cv.folds) + " folds asked for)"
                                        : std::to_string(cv.folds) + "-fold cross-validation grouped by subject, stratified by emotion";
    if (cv.repeats > 1) method += ", repeated " + std::to_string(cv.repeats) + " times";
    method += ", a model trained per fold on the other folds";
  }
  if (vm.count("synthetic")) method += ", on synthetic data drawn from " + vm["synthetic"].as<std::string>();
  // No metric computed from nothing: every sample left out (another reference, too few subjects) is an error.
  if (result.confusion.total() == 0) {
    throw InputError(vm.count("dataset") ? vm["dataset"].as<std::string>() : "input",
                     "no sample could be tested" + (result.notes.empty() ? std::string() : ": " + result.notes.front()));
  }
  return result;
}

// "dir/F.png" with `suffix` before the extension: "dir/F-suffix.png" ("" leaves it).
std::string Suffixed(const std::string& file, const std::string& suffix) {
  if (suffix.empty()) return file;
  const std::filesystem::path p(file);
  return (p.parent_path() / (p.stem().string() + "-" + suffix + p.extension().string())).string();
}

// The reports of one test set (one per covariance), their comparisons, and
// the output files they make (named with `suffix` when there are several
// test sets), added to `files`; the text report printed to `text`.
void AddOutputs(const po::variables_map& vm, const std::vector<EvalReport>& reports, const std::vector<EvalResult>& results, const Rows& data,
                const std::vector<std::string>& ids, const std::vector<std::string>& subjects, const std::string& suffix,
                OutputSet& files, std::ostream& text) {
  std::vector<Comparison> comparisons;
  for (std::size_t a = 0; a < reports.size(); ++a) {
    for (std::size_t b = a + 1; b < reports.size(); ++b) comparisons.push_back(Compare(reports[a], results[a], reports[b], results[b], data.rows));
  }
  // Each written now (the predictions streamed), renamed into place with the others at the end.
  const auto add = [&](const std::string& path, const std::function<void(std::ostream&)>& write) {
    AtomicOutput& file = files.Add(path);
    write(file.stream());
    file.Finish();
  };
  if (vm.count("folds-out")) add(vm["folds-out"].as<std::string>(), [&](std::ostream& o) { o << FormatFoldFile(ids, subjects, results.front().folds); });
  if (vm.count("json")) add(Suffixed(vm["json"].as<std::string>(), suffix), [&](std::ostream& o) { WriteJsonReport(o, reports, results, data.rows, comparisons); });
  if (vm.count("csv")) add(Suffixed(vm["csv"].as<std::string>(), suffix), [&](std::ostream& o) { WriteCsvReport(o, reports, results, data.rows, comparisons); });
  if (vm.count("plot")) {
    for (const EvalReport& report : reports) {
      const std::string path = Suffixed(Suffixed(vm["plot"].as<std::string>(), suffix), reports.size() == 1 ? "" : std::string(Name(report.covariance)));
      add(path, [&](std::ostream& o) { o << RenderHeatMap(ConfusionHeatMap(report), path); });
    }
  }
  if (vm.count("plot-calibration")) {
    const std::string path = Suffixed(vm["plot-calibration"].as<std::string>(), suffix);
    add(path, [&](std::ostream& o) { o << RenderReliability(CalibrationPlot(reports), path); });
  }
  for (std::size_t k = 0; k < reports.size(); ++k) text << (k ? "\n" : "") << FormatTextReport(reports[k]);
  text << FormatComparisons(comparisons);
}

// --train A --test B ...: a model trained on A (per covariance) tests each B; one report per B, every file written together.
// With a model file for --train (`model`), that model tests each B.
int RunCrossDatabase(const po::variables_map& vm, const std::vector<std::optional<Covariance>>& covariances, const ClassifierOptions& classifier,
                     const MeasureOptions& measure, std::optional<ModelsByReference>& model, Progress& progress, std::ostream& out, std::ostream& err) {
  const std::string train_path = vm["train"].as<std::string>();
  const std::vector<std::string> tests = vm["test"].as<std::vector<std::string>>();
  Rows train;
  std::string trained_on;
  if (model) {
    Model& m = model->models.begin()->second;
    if (vm["classes"].as<std::string>() == "six") m = WithoutEmotion(m, Emotion::kNeutral);
    trained_on = "the model " + train_path + " (" + (m.provenance.source.empty() ? std::string("of unknown source") : "from " + m.provenance.source) + ")";
  } else {
    train = LabelledRows(*OpenFapSourceAt(train_path, vm, measure), train_path, vm, progress, err);
    SixClasses(vm, train, train_path, err);
    if (train.rows.empty()) throw InputError(train_path, "no labelled sample to train on");
    trained_on = "trained on " + train_path + " (" + Counted(train.rows.size(), "labelled sample") + ")";
  }
  const std::vector<std::string> stems = UniqueStems(tests);
  OutputSet files;
  std::ostringstream text;
  std::size_t failed = train.failed;
  for (std::size_t t = 0; t < tests.size(); ++t) {
    const auto source = OpenFapSourceAt(tests[t], vm, measure);
    if (model) CheckTableMeasurement(*source, model->measurement, tests[t]);
    Rows test = LabelledRows(*source, tests[t], vm, progress, err);
    SixClasses(vm, test, tests[t], err);
    if (test.rows.empty()) throw InputError(tests[t], "no labelled sample to test on");
    failed += test.failed;
    std::vector<EvalResult> results;
    std::vector<EvalReport> reports;
    for (const auto& covariance : covariances) {
      ClassifierOptions options = classifier;
      options.covariance = covariance;
      const Model* fixed = model ? &model->models.begin()->second : nullptr;
      EvalResult result = fixed ? EvaluateModel(*fixed, train_path, test.rows, ColumnSelection(test.faps, fixed->faps(), tests[t]), options)
                                : CrossDatabase(train.rows, train.faps, test.rows, test.faps, options, train_path);
      if (result.confusion.total() == 0) {
        throw InputError(tests[t], "no sample could be tested" + (result.notes.empty() ? std::string() : ": " + result.notes.front()));
      }
      const std::string method = "cross-database: " + trained_on + ", tested on " + tests[t] + " (" + Counted(test.rows.size(), "labelled sample") + ")";
      reports.push_back(Summarize(result, test.rows, method, options, test.skipped, test.failed, vm["seed"].as<std::uint64_t>()));
      results.push_back(std::move(result));
    }
    std::vector<std::string> ids, subjects;
    for (const auto& r : test.rows) {
      ids.push_back(r.id);
      subjects.push_back(r.subject);
    }
    if (t) text << "\n";
    AddOutputs(vm, reports, results, test, ids, subjects, tests.size() == 1 ? "" : stems[t], files, text);
  }
  progress.Clear();
  files.Commit();
  out << text.str();
  return failed > 0 ? 1 : 0;
}

}  // namespace

int RunEvaluate(const Args& args, std::ostream& out, std::ostream& err) {
  const po::options_description options = Options();
  po::variables_map vm;
  if (ParseDatasetArgs(args, options, vm, out,
                "usage: fapbayes evaluate DATASET|FAPS.csv [--folds K | --loso] [--repeats R --seed S] [--json F] [--csv F] [--plot F.png]\n"
                "       fapbayes evaluate --train A --test B [--test C ...]   (cross-database: train on A, test on each)\n"
                "       fapbayes evaluate DATASET --model M --no-train\n"
                "       fapbayes evaluate --synthetic MODEL [--per-class N --subjects S]\n\n"
                "How well are emotions recognised on people never seen? Cross-validation in folds grouped by subject\n"
                "(no subject in both the training and the test part) and stratified by emotion: per fold, train as\n"
                "`train` does and classify as `classify` does. Prints accuracy with a 95% Wilson interval, mean +- sd\n"
                "over folds and repeats, confusion matrices, per-class precision/recall/F1, macro-F1 and the calibration of\n"
                "the posteriors (log-loss, Brier score, expected calibration error). --covariance diagonal,shared evaluates\n"
                "each on the same folds and compares them with McNemar's exact test.")) {
    return 0;
  }
  CheckFlags(vm);
  std::vector<std::optional<Covariance>> covariances;
  for (Covariance c : CovariancesFrom(vm)) covariances.emplace_back(c);
  if (covariances.empty()) covariances.emplace_back(std::nullopt);  // the model's default
  po::variables_map single = vm;  // the options but the list of covariances (each run sets its own); rda's blend is checked against it
  single.erase("covariance");
  if (std::find(covariances.begin(), covariances.end(), std::optional<Covariance>(Covariance::kRda)) != covariances.end()) {
    single.insert({"covariance", po::variable_value(std::string("rda"), false)});
  }
  const ClassifierOptions classifier = ClassifierOptionsFrom(single);
  const bool fixed = vm.count("no-train") > 0;
  // A fixed model's measurement is the one to measure with (an explicit, different --measurement is an error).
  std::optional<ModelsByReference> fixed_model;
  if (fixed) fixed_model = LoadModels({vm["model"].as<std::string>()}, vm, {}, {}, false);
  if (vm.count("train") && EndsWith(vm["train"].as<std::string>(), ".json")) fixed_model = LoadModels({vm["train"].as<std::string>()}, vm, {}, {}, false);
  const MeasureOptions measure =
      ForFlag("--measurement", [&] { return MeasureOptionsByName(fixed_model ? fixed_model->measurement : vm["measurement"].as<std::string>()); });
  Progress progress(err, "evaluate");
  if (vm.count("train")) return RunCrossDatabase(vm, covariances, classifier, measure, fixed_model, progress, out, err);
  Rows data = ReadRows(vm, measure, fixed_model, progress, err);
  std::vector<std::string> ids, subjects;
  for (const auto& r : data.rows) {
    ids.push_back(r.id);
    subjects.push_back(r.subject);
  }
  std::vector<EvalResult> results;
  std::vector<EvalReport> reports;
  for (const auto& covariance : covariances) {
    ClassifierOptions options = classifier;
    options.covariance = covariance;
    std::string method;
    EvalResult result = EvaluateOnce(vm, data, ids, subjects, options, fixed_model, progress, err, method);
    reports.push_back(Summarize(result, data.rows, method, options, data.skipped, data.failed, vm["seed"].as<std::uint64_t>()));
    results.push_back(std::move(result));
  }
  progress.Clear();  // the report and notes on lines of their own
  OutputSet files;
  std::ostringstream text;
  AddOutputs(vm, reports, results, data, ids, subjects, "", files, text);
  files.Commit();
  out << text.str();
  return data.failed > 0 ? 1 : 0;
}

}  // namespace fapbayes::cli

// Helpers shared by the subcommands: option parsing, error reporting,
// progress on a terminal.
#pragma once

#include <boost/program_options.hpp>

#include <chrono>
#include <functional>
#include <istream>
#include <map>
#include <set>
#include <ostream>
#include <string>

#include "commands.hpp"
#include "classify/classifier.hpp"
#include "core/error.hpp"
#include "detect/detect.hpp"
#include "landmarks/dataset.hpp"
#include "measure/fap_source.hpp"
#include "measure/fap_table.hpp"
#include "model/model.hpp"

namespace fapbayes::cli {

namespace po = boost::program_options;

// Parses args (exact option names: no abbreviations); true when --help was
// asked for (the help has been printed to out). The output files named by
// -o/--output (unless `output_is_folder`), --json, --csv, --plot,
// --plot-calibration and --folds-out are checked first: UsageError when one
// cannot be written (a folder, a missing folder, no permission).
bool ParseArgs(const Args& args, const po::options_description& options, const po::positional_options_description& positional,
               po::variables_map& vm, std::ostream& out, const std::string& usage, bool output_is_folder = false);

// Shows "command: N of T images, R/s" on stderr, on a line of its own that is
// cleared before any other message (Clear), at most 5 times a second, only
// when stderr is a terminal (never in pipes or logs). `unit` is what the
// command counts (sample, image), in the singular; `total` 0 = unknown.
class Progress {
 public:
  Progress(std::ostream& err, std::string label, std::string unit = "sample", std::size_t total = 0);
  ~Progress();
  void Update(std::size_t done);
  // Erases the progress line (before a message; the next Update draws it again).
  void Clear();

 private:
  std::ostream& err_;
  std::string label_, unit_;
  std::size_t total_;
  bool enabled_;
  bool shown_ = false;
  std::chrono::steady_clock::time_point start_, last_;
};

// Batch options that print each bad sample to err as "fapbayes <command>: <error>",
// with --strict and --threads of the dataset options.
BatchOptions ReportingBatchOptions(const std::string& command, const po::variables_map& vm, std::ostream& err, Progress& progress);
// Prints the closing summary of a batch (failed and skipped counts); returns the exit status.
int FinishBatch(const std::string& command, const BatchSummary& summary, std::ostream& err);

// --priors, --variance, --var-smoothing, --covariance and the classifier options they give.
void AddClassifierOptions(po::options_description& options);
ClassifierOptions ClassifierOptionsFrom(const po::variables_map& vm);
// The --covariance list (empty when not given).
std::vector<Covariance> CovariancesFrom(const po::variables_map& vm);
// The one gender rule of every command: a given gender uses that gender's
// cells where the model has them, else the mixt cells; when the model has
// no cells of that gender at all, a note on err says so.
void NoteGenderFallback(const std::string& command, const po::variables_map& vm, const Model& model, const std::string& where, std::ostream& err);
// The gender note, and an --intensity that the model has no cells for is an error naming the model.
void CheckRequestedLabels(const std::string& command, const po::variables_map& vm, const Model& model, const std::string& where, std::ostream& err);

// Runs f; a UsageError of the library (which names no flags) is reported
// with the flag whose value it concerns: "--format: unknown ...".
template <typename F>
auto ForFlag(const std::string& flag, F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const UsageError& e) {
    throw UsageError(flag + ": " + e.what());
  }
}
// A flag's value outside its range is a usage error naming the flag.
inline void RequireFlag(bool ok, const std::string& flag, const std::string& expected) {
  if (!ok) throw UsageError(flag + " must be " + expected);
}


// The rule of every command's outputs, which ParseArgs applies: an output
// (-o, --json, --csv, --plot, --events, --landmarks, --out, --out-dir,
// --draw, ...) that is one of the inputs named on the command line, or a
// folder holding one, would destroy it; two outputs that are one file (or
// one inside the other) would lose one. Either is a UsageError.
void CheckOutputsAgainstInputs(const po::variables_map& vm);

// A folder that a command writes several outputs into (`flag` names it in
// messages), made when missing. A folder that is not empty would mix this
// run's files with a previous run's: a UsageError unless `force`, which
// removes the previous run's files first (those `previous_run` says are
// its, by name); other files are kept. Also a UsageError when the folder
// cannot be written (OutputFolderProblem).
void PrepareOutputFolder(const std::string& flag, const std::string& dir, bool force, const std::function<bool(const std::string&)>& previous_run);

// ParseArgs with the dataset as the positional argument.
bool ParseDatasetArgs(const Args& args, const po::options_description& options, po::variables_map& vm, std::ostream& out, const std::string& usage);

// Dataset (positional) or a pair (--neutral/--expressive with optional labels).
// Also --measurement (for landmark data), --strict and --threads.
// `pairs`: also the options of a single pair or photograph (--neutral,
// --expressive, --image, ...; not for train and evaluate, which need datasets).
void AddDatasetOptions(po::options_description& options, bool pairs = true);
std::unique_ptr<DatasetReader> OpenDataset(const po::variables_map& vm);
// The rows to work on: the pair, the dataset or the FAP table named in vm,
// with --gender and --intensity (when given) replacing every row's labels.
// `keep_unlabelled`: CK+ sequences without an emotion file too (for classify).
std::unique_ptr<FapSource> OpenFapSource(const po::variables_map& vm, const MeasureOptions& measurement, bool keep_unlabelled = false);

// A FAP table's rows against models of another measurement would be scored
// wrongly: InputError naming `input` and both measurements when `source`
// (a table that says its measurement, or the default when it does not) and
// `measurement` (the models') differ. Landmark data is measured with the
// models' measurement, so it always agrees.
void CheckTableMeasurement(const FapSource& source, const std::string& measurement, const std::string& input);

// The warning for labelled samples whose emotion the model has no cell of
// (they count as wrong): "" when there are none, else one line.
std::string UnpredictableLabelsWarning(const std::string& command, const std::map<Emotion, std::size_t>& unknown);

// The photographs named by args: files, folders (their photographs, in name
// order) and "-" (one path per line of `in`). InputError for a folder without photographs.
std::vector<std::string> ImageList(const std::vector<std::string>& args, std::istream& in);

// The k-th of N interleaved parts of a list ("k/N", 1 <= k <= N): items
// k - 1, k - 1 + N, ... (UsageError otherwise), so that N processes of a
// cluster share a list and their outputs together are the whole.
std::vector<std::string> Shard(const std::vector<std::string>& items, const std::string& spec);

// --predictor and --upsample (checked), for the commands that detect faces.
DetectOptions DetectOptionsFrom(const po::variables_map& vm);

// Output names from the images' stems; images of the same stem (in other
// folders) get -2, -3, ... in the order given, so none overwrites another;
// nor does any take a name in `reserved` (the command's own files).
std::vector<std::string> UniqueStems(const std::vector<std::string>& images, const std::set<std::string>& reserved = {});

// The models of a batch, one per reference, and the measurement to use.
struct ModelsByReference {
  std::map<Reference, Model> models;
  std::map<Reference, std::string> names;  // the file each came from
  std::string measurement;                  // the models' measurement, or the explicit --measurement
};
// --model (up to one per reference; default: the shipped model of each
// reference in `defaults`). With `six_classes`, neutral is left out. Errors
// before any work: a reference in `needed` without a model (naming the
// model and both references), two models of one reference, models measured
// differently, an explicit --measurement other than the models'.
ModelsByReference LoadModels(const po::variables_map& vm, const std::vector<Reference>& defaults, const std::vector<Reference>& needed, bool six_classes);
// The same for the model files `paths` (default when empty: as above).
ModelsByReference LoadModels(std::vector<std::string> paths, const po::variables_map& vm, const std::vector<Reference>& defaults,
                             const std::vector<Reference>& needed, bool six_classes);

}  // namespace fapbayes::cli

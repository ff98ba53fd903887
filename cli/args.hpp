// The command line of a subcommand: options parsed (exact names), flags
// checked, and the rule that no output destroys an input or another output.
#pragma once

#include <boost/program_options.hpp>

#include <functional>
#include <ostream>
#include <string>

#include "commands.hpp"
#include "core/error.hpp"

namespace fapbayes::cli {

namespace po = boost::program_options;

// Parses args (exact option names: no abbreviations); true when --help was
// asked for (the help has been printed to out). The output files named by
// -o/--output (unless `output_is_folder`), --json, --csv, --plot,
// --plot-calibration and --folds-out are checked first: UsageError when one
// cannot be written (a folder, a missing folder, no permission).
bool ParseArgs(const Args& args, const po::options_description& options, const po::positional_options_description& positional,
               po::variables_map& vm, std::ostream& out, const std::string& usage, bool output_is_folder = false);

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

}  // namespace fapbayes::cli

#include "args.hpp"

#include <algorithm>
#include <filesystem>
#include <set>

#include "core/output.hpp"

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

}  // namespace fapbayes::cli

// The table of subcommands and the dispatcher (RunCli), shared by main and the tests.
#include <iostream>
#include <new>

#include "commands.hpp"
#include "common.hpp"
#include "core/output.hpp"
#include "core/version.hpp"

namespace fapbayes::cli {

const std::vector<Command>& Commands() {
  static const std::vector<Command> commands = {
      {"detect", RunDetect, "find faces and their 68 landmarks in photographs (dlib)"},
      {"extract", RunExtract, "measure FAPs from neutral/expressive landmark pairs"},
      {"classify", RunClassify, "recognise the emotion of pairs, datasets or FAP tables"},
      {"timeline", RunTimeline, "per-frame emotion timelines of landmark sequences (OpenFace CSVs, frame folders)"},
      {"evaluate", RunEvaluate, "cross-validate by subject: accuracy, confusion matrices, reports"},
      {"train", RunTrain, "train a model from labelled data"},
      {"synth", RunSynth, "make labelled synthetic datasets from a model"},
      {"animate", RunAnimate, "write MPEG-4 .fap animations between emotions"},
      {"model", RunModel, "import statistics, show or merge models"},
      {"face", RunFace, "import a mean neutral face for synthesis"},
  };
  return commands;
}

namespace {
void PrintUsage(std::ostream& out) {
  out << "usage: fapbayes <command> [options]   (fapbayes <command> --help or fapbayes help <command> for each; fapbayes --version)\n\ncommands:\n";
  for (const auto& c : Commands()) out << "  " << c.name << std::string(12 - std::string(c.name).size(), ' ') << c.summary << "\n";
}
}  // namespace

// Standard output is checked once the command is done: a write that
// failed (a full disk, a closed pipe, /dev/full) sets the stream's error
// state, which a final flush reveals; the command then fails whatever it
// returned.
int CheckedOutput(int status, std::ostream& out, std::ostream& err, const std::string& prefix) {
  out.flush();
  if (out) return status;
  err << prefix << "standard output: write error (disk full, or the reader of a pipe gone?): the output is incomplete\n";
  return 1;
}

int RunCli(const Args& argv, std::ostream& out, std::ostream& err) {
  if (!argv.empty() && argv[0] == "--version") {
    out << "fapbayes " << Version() << "\n";
    return CheckedOutput(0, out, err, "fapbayes: ");
  }
  if (argv.size() == 2 && argv[0] == "help") return RunCli({argv[1], "--help"}, out, err);  // help CMD = CMD --help
  if (argv.empty() || argv[0] == "--help" || argv[0] == "-h" || argv[0] == "help") {
    PrintUsage(argv.empty() ? err : out);
    return argv.empty() ? 2 : CheckedOutput(0, out, err, "fapbayes: ");
  }
  for (const auto& c : Commands()) {
    if (argv[0] != c.name) continue;
    const Args args(argv.begin() + 1, argv.end());
    const std::string prefix = std::string("fapbayes ") + c.name + ": ";
    try {
      return CheckedOutput(c.run(args, out, err), out, err, prefix);
    } catch (const UsageError& e) {
      err << prefix << e.what() << "\n(see fapbayes " << c.name << " --help)\n";
      return 2;
    } catch (const po::too_many_positional_options_error&) {
      err << prefix << "too many arguments: every input is named once, options start with -- (quote a path with spaces)\n(see fapbayes " << c.name
          << " --help)\n";
      return 2;
    } catch (const po::error& e) {
      err << prefix << e.what() << "\n(see fapbayes " << c.name << " --help)\n";
      return 2;
    } catch (const InputError& e) {
      err << prefix << e.what() << "\n";
      return 1;
    } catch (const WriteError& e) {
      err << prefix << e.what() << "\n";
      return 1;
    } catch (const std::bad_alloc&) {
      err << prefix << "out of memory: the work needs more memory than this process could get (a smaller input, fewer repeats or inputs at a time)\n";
      return 1;
    } catch (const std::exception& e) {
      err << prefix << "error: " << e.what() << "\n";
      return 1;
    }
  }
  err << "fapbayes: unknown command \"" << argv[0] << "\"\n";
  PrintUsage(err);
  return 2;
}

}  // namespace fapbayes::cli


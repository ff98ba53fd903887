// The fapbayes subcommands. Each takes its arguments (without the program
// and subcommand names) and the streams to write to, and returns the exit
// status: 0 all good, 1 some inputs failed, 2 usage error. Only this layer
// catches errors and prints them, as "fapbayes <command>: <message>".
#pragma once

#include <functional>
#include <ostream>
#include <string>
#include <vector>

namespace fapbayes::cli {

using Args = std::vector<std::string>;

using CommandFn = int (*)(const Args& args, std::ostream& out, std::ostream& err);

struct Command {
  const char* name;
  CommandFn run;
  const char* summary;
};
const std::vector<Command>& Commands();

// Runs the whole command line (argv[1..]) in-process: used by main and by tests.
int RunCli(const Args& argv, std::ostream& out, std::ostream& err);

int RunExtract(const Args& args, std::ostream& out, std::ostream& err);
int RunFace(const Args& args, std::ostream& out, std::ostream& err);
int RunModel(const Args& args, std::ostream& out, std::ostream& err);
int RunTrain(const Args& args, std::ostream& out, std::ostream& err);
int RunClassify(const Args& args, std::ostream& out, std::ostream& err);
int RunSynth(const Args& args, std::ostream& out, std::ostream& err);
int RunAnimate(const Args& args, std::ostream& out, std::ostream& err);
int RunEvaluate(const Args& args, std::ostream& out, std::ostream& err);
int RunDetect(const Args& args, std::ostream& out, std::ostream& err);
int RunTimeline(const Args& args, std::ostream& out, std::ostream& err);

}  // namespace fapbayes::cli

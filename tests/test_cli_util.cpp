// The test helpers that run the command line (in process or as a program).
#include <cstdlib>
#include <sys/wait.h>

#include "commands.hpp"
#include "test_util.hpp"

namespace fapbayes::test {

CliResult RunCli(const std::vector<std::string>& argv) {
  std::ostringstream out, err;
  const int status = cli::RunCli(argv, out, err);
  return {status, out.str(), err.str()};
}

CliResult RunBinary(const std::string& arguments) { return RunShell(std::string(FAPBAYES_BINARY) + " " + arguments); }

CliResult RunShell(const std::string& command_line) {
  TempDir dir;
  const std::string command = "(" + command_line + ") >" + (dir / "out") + " 2>" + (dir / "err") + " </dev/null";
  const int raw = std::system(command.c_str());
  const int status = WIFEXITED(raw) ? WEXITSTATUS(raw) : 128 + WTERMSIG(raw);
  return {status, ReadAll(dir / "out"), ReadAll(dir / "err")};
}

}  // namespace fapbayes::test

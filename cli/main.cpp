// fapbayes: the command-line tool; one subcommand per file in cli/.
#include <fcntl.h>
#include <unistd.h>

#include <csignal>
#include <iostream>

#include "commands.hpp"
#include "core/output.hpp"

int main(int argc, char** argv) {
  // Standard streams that the caller closed are opened on /dev/null, so that
  // no output file is given their numbers (diagnostics would land in it).
  for (int fd = 0; fd <= 2; ++fd) {
    if (::fcntl(fd, F_GETFD) == -1 && ::open("/dev/null", fd == 0 ? O_RDONLY : O_WRONLY) != fd) return 2;
  }
  // A closed pipe is a write error that the command reports (exit 1), not a silent death by SIGPIPE.
  std::signal(SIGPIPE, SIG_IGN);
  // Ctrl-C, SIGTERM and SIGHUP leave no temporary files behind.
  fapbayes::RemoveTemporariesOnSignals();
  std::ios::sync_with_stdio(false);
  const fapbayes::cli::Args args(argv + 1, argv + argc);
  return fapbayes::cli::RunCli(args, std::cout, std::cerr);
}

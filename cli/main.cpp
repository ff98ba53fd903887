// fapbayes: the command-line tool; one subcommand per file in cli/.
#include <iostream>

#include "commands.hpp"

int main(int argc, char** argv) {
  std::ios::sync_with_stdio(false);
  const fapbayes::cli::Args args(argv + 1, argv + argc);
  return fapbayes::cli::RunCli(args, std::cout, std::cerr);
}

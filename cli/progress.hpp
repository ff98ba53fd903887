// Progress on a terminal, and how a batch reports its bad items and ends.
#pragma once

#include <boost/program_options.hpp>

#include <chrono>
#include <ostream>
#include <string>

#include "core/batch.hpp"

namespace fapbayes::cli {

namespace po = boost::program_options;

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

}  // namespace fapbayes::cli

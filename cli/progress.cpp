#include "progress.hpp"

#include <unistd.h>
#include <cstdio>
#include <iostream>

#include "core/error.hpp"
#include "core/text.hpp"

namespace fapbayes::cli {

Progress::Progress(std::ostream& err, std::string label, std::string unit, std::size_t total)
    : err_(err), label_(std::move(label)), unit_(std::move(unit)), total_(total), enabled_(&err == &std::cerr && ::isatty(2) == 1),
      start_(std::chrono::steady_clock::now()), last_(start_) {}

Progress::~Progress() { Clear(); }

void Progress::Clear() {
  if (shown_) err_ << "\r\033[K" << std::flush;
  shown_ = false;
}

void Progress::Update(std::size_t done) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (shown_ && now - last_ < std::chrono::milliseconds(200)) return;
  if (!shown_ && now - start_ < std::chrono::milliseconds(200)) return;  // short runs show nothing
  last_ = now;
  shown_ = true;
  const double seconds = std::chrono::duration<double>(now - start_).count();
  char rate[32];
  std::snprintf(rate, sizeof rate, ", %.0f/s", seconds > 0 ? static_cast<double>(done) / seconds : 0.0);
  err_ << "\r\033[K" << label_ << ": " << (total_ ? std::to_string(done) + " of " + Counted(total_, unit_) : Counted(done, unit_)) << rate << std::flush;
}

BatchOptions ReportingBatchOptions(const std::string& command, const po::variables_map& vm, std::ostream& err, Progress& progress) {
  BatchOptions options;
  options.strict = vm.count("strict") > 0;
  options.threads = vm["threads"].as<int>();
  options.on_error = [&err, &progress, command](const InputError& e) {
    progress.Clear();
    err << "fapbayes " << command << ": " << e.what() << "\n";
  };
  options.on_progress = [&progress](std::size_t done) { progress.Update(done); };
  return options;
}

int FinishBatch(const std::string& command, const BatchSummary& summary, std::ostream& err) {
  if (summary.skipped > 0) {
    err << "fapbayes " << command << ": skipped " << Counted(summary.skipped, "entry", "entries");
    if (!summary.skip_reasons.empty()) err << " (e.g. " << summary.skip_reasons.front() << ")";
    err << "\n";
  }
  if (summary.failed > 0) {
    err << "fapbayes " << command << ": " << summary.failed << " of " << Counted(summary.failed + summary.processed, "sample") << " failed (see above)\n";
    return 1;
  }
  return 0;
}

}  // namespace fapbayes::cli

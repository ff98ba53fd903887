// Batch processing shared by every stage: a batch goes on past bad items,
// each reported to on_error, and says at the end how many were processed,
// failed or skipped; with `strict`, the first bad item's InputError is
// rethrown instead. Stateless; fn and the callbacks run on the calling thread.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "core/error.hpp"

namespace fapbayes {

struct BatchOptions {
  bool strict = false;
  // Readers may load or parse ahead on this many threads (0 = every core:
  // ForEachSample's landmark files, a FAP table's lines); items still reach
  // fn one at a time, in their order, on the calling thread.
  int threads = 1;
  std::function<void(const InputError&)> on_error;     // a bad sample
  std::function<void(std::size_t done)> on_progress;   // after each sample
};
struct BatchSummary {
  std::size_t processed = 0;
  std::size_t failed = 0;
  std::size_t skipped = 0;  // left out on purpose by the reader (see skip_reasons)
  std::vector<std::string> skip_reasons;
};
// Calls step until it returns false; an InputError from a step counts as a
// failed item and the batch goes on (unless strict).
BatchSummary RunBatch(const BatchOptions& options, const std::function<bool()>& step);
// One step of a batch, for sources that push their items: false when item
// returned false (no item); an InputError from it counts as failed (unless
// strict), otherwise the item counts as processed; progress is told.
bool RunBatchItem(const BatchOptions& options, BatchSummary& summary, const std::function<bool()>& item);
}  // namespace fapbayes

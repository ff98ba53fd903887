#include "core/batch.hpp"

namespace fapbayes {

bool RunBatchItem(const BatchOptions& options, BatchSummary& summary, const std::function<bool()>& item) {
  try {
    if (!item()) return false;
    ++summary.processed;
  } catch (const InputError& e) {
    if (options.strict) throw;
    ++summary.failed;
    if (options.on_error) options.on_error(e);
  }
  if (options.on_progress) options.on_progress(summary.processed + summary.failed);
  return true;
}

BatchSummary RunBatch(const BatchOptions& options, const std::function<bool()>& step) {
  BatchSummary summary;
  while (RunBatchItem(options, summary, step)) {
  }
  return summary;
}

}  // namespace fapbayes

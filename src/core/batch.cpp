#include "core/batch.hpp"

namespace fapbayes {

BatchSummary RunBatch(const BatchOptions& options, const std::function<bool()>& step) {
  BatchSummary summary;
  while (true) {
    try {
      if (!step()) break;
      ++summary.processed;
    } catch (const InputError& e) {
      if (options.strict) throw;
      ++summary.failed;
      if (options.on_error) options.on_error(e);
    }
    if (options.on_progress) options.on_progress(summary.processed + summary.failed);
  }
  return summary;
}

}  // namespace fapbayes

// Work spread over threads.
#pragma once

#include <cstddef>
#include <functional>

namespace fapbayes {

// Runs fn(i) for every i < n on `threads` threads (0 = every core); each i
// once, in no particular order. The first exception thrown by fn is
// rethrown once every thread has finished.
void ParallelFor(std::size_t n, int threads, const std::function<void(std::size_t)>& fn);

// The threads `threads` stands for (0 = every core, at least 1).
std::size_t ThreadCount(int threads);

}  // namespace fapbayes

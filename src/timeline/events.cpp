#include <algorithm>

#include "timeline/timeline.hpp"

namespace fapbayes {

std::vector<TimelineEvent> FindEvents(const std::vector<TimelineFrame>& frames) {
  std::vector<TimelineEvent> events;
  for (std::size_t k = 0; k < frames.size();) {
    const Emotion e = frames[k].emotion;
    std::size_t end = k;
    while (end + 1 < frames.size() && frames[end + 1].emotion == e) ++end;
    if (e != Emotion::kNeutral) {
      // Apex: the frame of the largest FAP norm averaged over the 5 frames
      // around it (the expression's peak, with landmark noise averaged
      // out; the posteriors saturate near 1 over most of a run), or of the
      // highest filtered posterior when no frame of the run was measured.
      TimelineEvent ev{e, k, k, end, 0.0};
      const auto size = [&](std::size_t j) {
        return frames[j].classified ? frames[j].faps.array().isNaN().select(0.0, frames[j].faps.array()).matrix().norm() : -1.0;
      };
      double norm = -1;
      for (std::size_t j = k; j <= end; ++j) {
        double sum = 0;
        int n = 0;
        for (std::size_t i = j > k + 2 ? j - 2 : k; i <= std::min(end, j + 2); ++i) {
          if (size(i) >= 0) {
            sum += size(i);
            ++n;
          }
        }
        const double mean_size = n ? sum / n : -1.0;
        const double p = frames[j].filtered[static_cast<std::size_t>(e)];
        if (mean_size > norm || (norm < 0 && p > frames[ev.apex].filtered[static_cast<std::size_t>(e)])) {
          norm = std::max(norm, mean_size);
          ev.apex = j;
        }
      }
      ev.peak = frames[ev.apex].filtered[static_cast<std::size_t>(e)];
      events.push_back(ev);
    }
    k = end + 1;
  }
  return events;
}

}  // namespace fapbayes

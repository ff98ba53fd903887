#include "eval/calibration.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace fapbayes {

Calibration Calibrate(const std::vector<Emotion>& truth, const std::vector<const Prediction*>& predictions) {
  if (truth.size() != predictions.size()) throw std::invalid_argument("Calibrate: " + std::to_string(truth.size()) + " labels for " + std::to_string(predictions.size()) + " predictions");
  Calibration c;
  c.samples = truth.size();
  if (c.samples == 0) return c;
  std::array<double, kCalibrationBins> right{}, confidence{};
  for (std::size_t k = 0; k < truth.size(); ++k) {
    const Prediction& p = *predictions[k];
    const auto t = static_cast<std::size_t>(truth[k]);
    c.log_loss -= std::log(std::clamp(p.posterior[t], 1e-15, 1.0));
    for (std::size_t e = 0; e < kNumEmotions; ++e) {
      const double d = p.posterior[e] - (e == t ? 1.0 : 0.0);
      c.brier += d * d;
    }
    const double top = p.posterior[static_cast<std::size_t>(p.emotion)];
    const int bin = std::min(kCalibrationBins - 1, static_cast<int>(std::floor(top * kCalibrationBins)));
    ++c.bin_count[static_cast<std::size_t>(bin)];
    right[static_cast<std::size_t>(bin)] += p.emotion == truth[k];
    confidence[static_cast<std::size_t>(bin)] += top;
  }
  const double n = static_cast<double>(c.samples);
  c.log_loss /= n;
  c.brier /= n;
  for (std::size_t b = 0; b < kCalibrationBins; ++b) {
    if (c.bin_count[b] == 0) continue;
    const double m = static_cast<double>(c.bin_count[b]);
    c.bin_accuracy[b] = right[b] / m;
    c.bin_confidence[b] = confidence[b] / m;
    c.ece += m / n * std::abs(c.bin_accuracy[b] - c.bin_confidence[b]);
  }
  return c;
}

McNemar McNemarExact(const std::vector<bool>& first_right, const std::vector<bool>& second_right) {
  if (first_right.size() != second_right.size()) throw std::invalid_argument("McNemarExact: unpaired predictions");
  McNemar m;
  for (std::size_t k = 0; k < first_right.size(); ++k) {
    m.only_first += first_right[k] && !second_right[k];
    m.only_second += !first_right[k] && second_right[k];
  }
  const std::size_t n = m.only_first + m.only_second;
  if (n == 0) return m;
  // Binomial(n, 1/2) tail in log space (n may be large).
  const std::size_t low = std::min(m.only_first, m.only_second);
  double tail = 0;
  for (std::size_t k = 0; k <= low; ++k) {
    const double log_term = std::lgamma(static_cast<double>(n) + 1) - std::lgamma(static_cast<double>(k) + 1) -
                            std::lgamma(static_cast<double>(n - k) + 1) - static_cast<double>(n) * std::log(2.0);
    tail += std::exp(log_term);
  }
  m.p_value = std::min(1.0, 2 * tail);
  return m;
}

}  // namespace fapbayes

#include "eval/confusion.hpp"

#include <cmath>

namespace fapbayes {

Eigen::Matrix<double, kNumEmotions, kNumEmotions> ConfusionMatrix::RowNormalised() const {
  Eigen::Matrix<double, kNumEmotions, kNumEmotions> out = counts_;
  for (int r = 0; r < kNumEmotions; ++r) {
    const double n = counts_.row(r).sum();
    if (n > 0) out.row(r) /= n;
  }
  return out;
}

double ConfusionMatrix::Precision(Emotion e) const {
  const double predicted = counts_.col(static_cast<int>(e)).sum();
  return predicted > 0 ? counts_(static_cast<int>(e), static_cast<int>(e)) / predicted : 0.0;
}

double ConfusionMatrix::Recall(Emotion e) const {
  const double actual = counts_.row(static_cast<int>(e)).sum();
  return actual > 0 ? counts_(static_cast<int>(e), static_cast<int>(e)) / actual : 0.0;
}

double ConfusionMatrix::F1(Emotion e) const {
  const double p = Precision(e), r = Recall(e);
  return p + r > 0 ? 2 * p * r / (p + r) : 0.0;
}

bool ConfusionMatrix::Occurs(Emotion e) const {
  return counts_.row(static_cast<int>(e)).sum() > 0 || counts_.col(static_cast<int>(e)).sum() > 0;
}

double ConfusionMatrix::MacroF1() const {
  double sum = 0;
  int n = 0;
  for (const auto& info : Emotions()) {
    if (!Occurs(info.emotion)) continue;
    sum += F1(info.emotion);
    ++n;
  }
  return n > 0 ? sum / n : 0.0;
}

Interval WilsonInterval(double k, double n, double z) {
  if (n <= 0) return {0.0, 1.0};
  const double p = k / n, z2 = z * z;
  const double centre = (p + z2 / (2 * n)) / (1 + z2 / n);
  const double half = z * std::sqrt(p * (1 - p) / n + z2 / (4 * n * n)) / (1 + z2 / n);
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

}  // namespace fapbayes

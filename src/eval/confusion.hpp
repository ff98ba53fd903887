// Confusion matrices and the metrics of a classification run.
//
// Rows are true emotions, columns predicted ones (Emotion order). Metrics:
// accuracy with a 95% Wilson score interval, per-class precision, recall
// and F1 (0 when undefined), macro-F1 over the classes that occur.
#pragma once

#include <array>
#include <string>

#include <Eigen/Core>

#include "core/labels.hpp"

namespace fapbayes {

class ConfusionMatrix {
 public:
  void Add(Emotion truth, Emotion predicted) { ++counts_(static_cast<int>(truth), static_cast<int>(predicted)); }
  void Add(const ConfusionMatrix& other) { counts_ += other.counts_; }
  const Eigen::Matrix<double, kNumEmotions, kNumEmotions>& counts() const { return counts_; }
  double total() const { return counts_.sum(); }
  double correct() const { return counts_.trace(); }
  double Accuracy() const { return total() > 0 ? correct() / total() : 0.0; }
  Eigen::Matrix<double, kNumEmotions, kNumEmotions> RowNormalised() const;
  double Precision(Emotion e) const;
  double Recall(Emotion e) const;
  double F1(Emotion e) const;
  // Mean F1 over the classes with at least one true or predicted sample.
  double MacroF1() const;
  bool Occurs(Emotion e) const;

 private:
  Eigen::Matrix<double, kNumEmotions, kNumEmotions> counts_ = Eigen::Matrix<double, kNumEmotions, kNumEmotions>::Zero();
};

// Wilson score interval for k successes in n trials at z = 1.959964 (95%).
struct Interval {
  double low, high;
};
Interval WilsonInterval(double k, double n, double z = 1.959963984540054);

}  // namespace fapbayes

// Calibration of posteriors: do predictions made with probability p come
// true a fraction p of the time?
//
//  - log-loss: the mean of -log p(true class), p clipped to [1e-15, 1]
//    (as scikit-learn's log_loss), natural log;
//  - Brier score: the mean over samples of sum_c (p_c - [c = true])^2 over
//    the seven classes (the six emotions and neutral; a class the model
//    lacks has p_c = 0 and adds 1 only where it is the true one), 0 best,
//    2 worst;
//  - expected calibration error (ECE): the top posterior of each sample in
//    10 equal-width bins of [0, 1] (a top posterior of exactly 1 goes in the
//    last), sum over bins of (n_bin / N) |accuracy_bin - mean top posterior_bin|.
// McNemar's exact test compares two classifiers' paired predictions: with
// b samples right only for the first and c right only for the second, the
// two-sided p-value is min(1, 2 sum_{k <= min(b, c)} C(b + c, k) / 2^(b + c))
// (1 when b + c = 0).
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include "classify/classifier.hpp"
#include "core/labels.hpp"

namespace fapbayes {

inline constexpr int kCalibrationBins = 10;

struct Calibration {
  std::size_t samples = 0;
  double log_loss = 0, brier = 0, ece = 0;
  std::array<std::size_t, kCalibrationBins> bin_count{};
  std::array<double, kCalibrationBins> bin_accuracy{}, bin_confidence{};  // 0 for empty bins
};

// Requires truth.size() == predictions.size(). No samples: samples = 0 and every number 0.
Calibration Calibrate(const std::vector<Emotion>& truth, const std::vector<const Prediction*>& predictions);

struct McNemar {
  std::size_t only_first = 0, only_second = 0;  // b and c
  double p_value = 1;
};
// first_right[k], second_right[k]: whether each classifier got sample k right.
McNemar McNemarExact(const std::vector<bool>& first_right, const std::vector<bool>& second_right);

}  // namespace fapbayes

// Evaluation reports: the numbers of a run, as an aligned text report, JSON,
// CSV, and a confusion-matrix heat map.
//
// Accuracy is pooled over every test prediction (over repeats: the mean of
// the repeats' accuracies), with a 95% Wilson score interval computed on
// the number of samples; plus the mean and sample sd of the per-fold
// accuracies and of the per-repeat accuracies. The confusion matrix sums
// the repeats. Every report names the protocol (method), the classifier
// and its covariance; calibration (eval/calibration.hpp) is over every
// test prediction, and per true intensity when the data has mild and strong.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include <map>

#include "eval/calibration.hpp"
#include "eval/cross_validation.hpp"
#include "plot/plot.hpp"

namespace fapbayes {

struct EvalReport {
  std::string method;  // e.g. "10-fold cross-validation grouped by subject, stratified by emotion"
  std::size_t samples = 0, subjects = 0, skipped = 0, failed = 0;
  int repeats = 1, folds = 0;
  std::uint64_t seed = 0;
  double accuracy = 0;
  Interval interval{0, 1};
  double fold_mean = 0, fold_sd = 0, repeat_mean = 0, repeat_sd = 0;
  ConfusionMatrix confusion;
  std::vector<Emotion> classes;  // the emotions that occur, truth or prediction
  std::vector<std::string> notes;
  std::string classifier;  // Classifier::Description, with the variance and priors
  Covariance covariance = Covariance::kDiagonal;
  Calibration calibration;
  std::map<Intensity, Calibration> calibration_by_intensity;  // mild and strong, when the data has both
};

EvalReport Summarize(const EvalResult& result, const std::vector<FapRow>& rows, std::string method, const ClassifierOptions& options,
                     std::size_t skipped, std::size_t failed, std::uint64_t seed);

// Two evaluations of the same protocol on the same data (the same folds),
// compared on their paired predictions: McNemar's exact test.
struct Comparison {
  Covariance first, second;
  double accuracy_first = 0, accuracy_second = 0;
  McNemar test;
};
Comparison Compare(const EvalReport& a, const EvalResult& ra, const EvalReport& b, const EvalResult& rb, const std::vector<FapRow>& rows);
std::string FormatComparisons(const std::vector<Comparison>& comparisons);

std::string FormatTextReport(const EvalReport& report);
// The reports' numbers and every prediction (id, subject, repeat, fold,
// truth, prediction, posteriors): one report is one JSON object; several
// (one per covariance) are {"evaluations": [...], "comparisons": [...]}.
// Written as formatted: the predictions are never held as text. Each
// prediction is one compact object on a line of its own.
void WriteJsonReport(std::ostream& out, const std::vector<EvalReport>& reports, const std::vector<EvalResult>& results, const std::vector<FapRow>& rows,
                     const std::vector<Comparison>& comparisons);
// One CSV: "metric" records (metric, emotion, value) then "prediction"
// records, the last column naming the covariance; "comparison" records last.
void WriteCsvReport(std::ostream& out, const std::vector<EvalReport>& reports, const std::vector<EvalResult>& results, const std::vector<FapRow>& rows,
                    const std::vector<Comparison>& comparisons);
// The row-normalised confusion matrix, counts in the cells' labels; the
// title names the protocol, the covariance and what the counts are.
HeatMap ConfusionHeatMap(const EvalReport& report);
// Reliability diagrams of the reports: per report, every prediction and
// (when the data has both) mild and strong apart.
ReliabilityPlot CalibrationPlot(const std::vector<EvalReport>& reports);



}  // namespace fapbayes

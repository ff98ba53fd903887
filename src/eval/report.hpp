// Evaluation reports: the numbers of a run, as an aligned text report, JSON,
// CSV, and a confusion-matrix heat map.
//
// Accuracy is pooled over every test prediction (over repeats: the mean of
// the repeats' accuracies), with a 95% Wilson score interval computed on
// the number of samples; plus the mean and sample sd of the per-fold
// accuracies and of the per-repeat accuracies. The confusion matrix sums
// the repeats.
#pragma once

#include <string>
#include <vector>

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
};

EvalReport Summarize(const EvalResult& result, const std::vector<FapRow>& rows, std::string method, std::size_t skipped,
                     std::size_t failed, std::uint64_t seed);

std::string FormatTextReport(const EvalReport& report);
// The report's numbers and every prediction (id, subject, repeat, fold, truth, prediction, posteriors).
std::string FormatJsonReport(const EvalReport& report, const EvalResult& result, const std::vector<FapRow>& rows);
// One CSV: "metric" records (metric, emotion, value) then "prediction" records.
std::string FormatCsvReport(const EvalReport& report, const EvalResult& result, const std::vector<FapRow>& rows);
// The row-normalised confusion matrix, counts in the cells' labels.
HeatMap ConfusionHeatMap(const EvalReport& report);

}  // namespace fapbayes

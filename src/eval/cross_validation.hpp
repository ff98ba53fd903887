// Evaluation of the classifier on labelled FAP rows: k-fold cross-validation
// grouped by subject (optionally repeated), or a fixed model on every row.
//
// Each fold trains a model on the other folds exactly as `train` does (one
// cell per emotion x gender x intensity, plus mixt) and classifies its rows
// exactly as `classify` does. Training statistics are accumulated once per
// fold and merged (exactly) for each training part, so a run costs one
// pass over the data plus the classification.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "classify/classifier.hpp"
#include "eval/confusion.hpp"
#include "eval/folds.hpp"
#include "measure/fap_source.hpp"
#include "measure/fap_table.hpp"

namespace fapbayes {

struct EvalPrediction {
  int repeat = 0;  // 0-based
  int fold = 0;    // 0-based; -1 for a fixed model
  std::size_t row = 0;
  Prediction prediction;
};

struct EvalResult {
  std::vector<EvalPrediction> predictions;    // every test prediction, by repeat then fold
  std::vector<std::vector<int>> folds;        // per repeat, per row
  ConfusionMatrix confusion;                  // summed over repeats
  std::vector<double> fold_accuracies;        // every fold of every repeat (folds with test rows)
  std::vector<double> repeat_accuracies;
  std::vector<std::string> notes;             // fallbacks and warnings
  int repeats = 1;
  int folds_per_repeat = 0;
  // The classifier that produced the predictions (Classifier::Description) and its covariance.
  std::string classifier;
  Covariance covariance = Covariance::kDiagonal;
  bool with_neutral = false;  // the classifier has the neutral class (posterior columns)
};

struct CvOptions {
  int folds = 10;
  bool leave_one_subject_out = false;
  int repeats = 1;
  std::uint64_t seed = 1;
  ClassifierOptions classifier;
  std::vector<int> fixed_folds;  // from a fold file (one repeat); empty = make them
  int fixed_fold_count = 0;
};

// Requires every row to have an emotion. `faps` are the rows' columns.
// progress(done, total) after each fold.
EvalResult CrossValidate(const std::vector<FapRow>& rows, const std::vector<int>& faps, const CvOptions& options,
                         const std::function<void(int, int)>& progress = {});
// Cross-database: a model trained on every row of `train` (exactly as
// `train` does; with scatter matrices unless the classifier is diagonal)
// classifies every row of `test` (fold -1). Both need emotions and one
// reference (InputError otherwise, naming the sample). `train_name` names
// the model in messages. A note says when subjects are in both (then
// `test` is not of people never seen).
EvalResult CrossDatabase(const std::vector<FapRow>& train, const std::vector<int>& train_faps, const std::vector<FapRow>& test,
                         const std::vector<int>& test_faps, const ClassifierOptions& options, const std::string& train_name);
// A fixed model on every row (fold -1).
// `columns` picks the model's FAP columns out of the rows'.
EvalResult EvaluateModel(const Model& model, const std::string& model_name, const std::vector<FapRow>& rows, const ColumnSelection& columns,
                         const ClassifierOptions& classifier);

}  // namespace fapbayes

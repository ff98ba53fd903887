// In-process timings on a FAP table, for compare_sklearn.py: training on all
// rows, classifying all rows (batch), and 10-fold cross-validation of 10,000
// rows (every 10th); best of 5 runs each, printed as JSON (seconds).
//   build/tests/bench/fapcsv_bench FAPS.csv
#include <chrono>
#include <iostream>

#include "classify/naive_bayes.hpp"
#include "classify/shared_covariance.hpp"
#include "eval/cross_validation.hpp"
#include "measure/fap_table.hpp"
#include "model/train.hpp"

using Clock = std::chrono::steady_clock;

template <typename F>
double Best(int runs, F&& f) {
  double best = 1e300;
  for (int r = 0; r < runs; ++r) {
    const auto t0 = Clock::now();
    f();
    best = std::min(best, std::chrono::duration<double>(Clock::now() - t0).count());
  }
  return best;
}

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: fapcsv_bench FAPS.csv\n";
    return 2;
  }
  using namespace fapbayes;
  FapTableReader reader(argv[1]);
  std::vector<FapRow> rows;
  FapRow row;
  while (reader.Next(row)) rows.push_back(row);
  const auto F = static_cast<Eigen::Index>(reader.faps().size());
  Eigen::MatrixXd X(static_cast<Eigen::Index>(rows.size()), F);
  for (std::size_t k = 0; k < rows.size(); ++k) X.row(static_cast<Eigen::Index>(k)) = rows[k].values.transpose();
  ClassifierOptions options;  // as scikit-learn's GaussianNB: ML variances, trained priors, naive Bayes
  options.variance = VarianceEstimate::kMaximumLikelihood;
  options.trained_priors = true;
  options.covariance = Covariance::kDiagonal;
  Model model;
  const double train = Best(5, [&] {
    Trainer t(reader.faps());
    for (const auto& r : rows) t.Add(r.emotion, r.gender, r.intensity, r.values);
    model = t.Finish({});
  });
  const GaussianNaiveBayes nb(model, options);
  std::vector<Prediction> out;
  const double classify = Best(5, [&] { nb.ClassifyBatch(X, rows.front().gender, rows.front().intensity, out); });
  std::vector<Emotion> labels;
  const double predict = Best(5, [&] { labels = nb.PredictBatch(X, rows.front().gender, rows.front().intensity); });
  std::size_t right = 0;
  for (std::size_t k = 0; k < rows.size(); ++k) right += rows[k].emotion == out[k].emotion;
  // The shared covariance (the default), as LinearDiscriminantAnalysis: trained priors.
  ClassifierOptions shared_options;
  shared_options.trained_priors = true;
  const SharedCovarianceBayes shared(model, shared_options);
  std::vector<Prediction> shared_out;
  const double shared_classify = Best(5, [&] { shared.ClassifyBatch(X, rows.front().gender, rows.front().intensity, shared_out); });
  std::vector<Emotion> shared_labels;
  const double shared_predict = Best(5, [&] { shared_labels = shared.PredictBatch(X, rows.front().gender, rows.front().intensity); });
  std::size_t shared_right = 0;
  for (std::size_t k = 0; k < rows.size(); ++k) shared_right += rows[k].emotion == shared_labels[k];
  // Every 10th row, 10,000 of them: all classes and subjects (synth writes the rows class by class).
  std::vector<FapRow> first;
  for (std::size_t k = 0; k < rows.size() && first.size() < 10000; k += 10) first.push_back(rows[k]);
  CvOptions cv;
  cv.classifier = options;
  double cv_accuracy = 0;
  const double cross = Best(5, [&] { cv_accuracy = CrossValidate(first, reader.faps(), cv).confusion.Accuracy(); });
  std::cout << "{\"samples\": " << rows.size() << ", \"faps\": " << F << ", \"train_s\": " << train << ", \"classify_s\": " << classify << ", \"predict_s\": " << predict
            << ", \"accuracy\": " << static_cast<double>(right) / static_cast<double>(rows.size()) << ", \"cv10_samples\": " << first.size()
            << ", \"cv10_s\": " << cross << ", \"cv10_accuracy\": " << cv_accuracy << ", \"shared_classify_s\": " << shared_classify
            << ", \"shared_predict_s\": " << shared_predict << ", \"shared_accuracy\": " << static_cast<double>(shared_right) / static_cast<double>(rows.size())
            << "}\n";
  return 0;
}

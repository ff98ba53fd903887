// Gaussian Bayes classification of the six emotions (and the neutral class
// where the model has it) over FAP values (FAPU), with the model's cells as
// observation model (paper, section 5): one classifier, observation models
// plugged in (classify/class_conditional.hpp, which also holds the
// statistics policy and the variance floor):
//
//  - diagonal (classify/naive_bayes.hpp): the paper's naive Bayes, a
//    variance per class and FAP, FAPs independent;
//  - shared (classify/shared_covariance.hpp): one covariance per intensity
//    pooled over that intensity's cells, OAS-shrunk toward its diagonal,
//    because FAPs move together (left and right, inner and outer points).
//
// This classifier owns, once for every observation model:
//  - intensity unknown: p(x | e) = sum_i w_ei p(x | e, i), a mixture over
//    the intensities at which e has cells and the model has usable ones,
//    weighted by the model's training counts when it records them, equally
//    otherwise. The predicted intensity is the most probable one for the
//    predicted emotion. Intensity given: classes without a cell at that
//    intensity are left out (posterior 0). A class without intensity
//    (neutral) is predicted with intensity none;
//  - priors: uniform over the model's emotions by default; trained = the
//    model's training counts per emotion;
//  - normalisation in log space: log p(e | x) = log P(e) + log p(x | e)
//    minus the log-sum-exp over the classes, shifted by its maximum so
//    nothing underflows;
//  - batches: blocks of rows scored by the observation model's kernels, on
//    every core for large batches; a row with an unavailable value (NaN) is
//    scored alone, with its exact marginal.
//
// Thread safety: a constructed Classifier is immutable; its const member
// functions may be called from several threads at once.
#pragma once

#include <array>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "classify/class_conditional.hpp"
#include "classify/sample_matrix.hpp"
#include "core/labels.hpp"
#include "model/model.hpp"

namespace fapbayes {

struct Prediction {
  Emotion emotion = Emotion::kAnger;
  Intensity intensity = Intensity::kUnknown;
  // Indexed by Emotion; emotions the model lacks have posterior 0 and log -inf.
  std::array<double, kNumEmotions> posterior{};
  std::array<double, kNumEmotions> log_posterior{};
};

class Classifier {
 public:
  // `observation` must have been built on `model` (its classes are
  // model.Emotions(), its columns the model's FAPs). Throws InputError
  // (naming `where`) when the model has no usable cell, or when trained
  // priors or the maximum-likelihood variance are asked of a model without
  // counts; std::invalid_argument when `observation` is null.
  Classifier(const Model& model, std::shared_ptr<const ClassConditional> observation, ClassifierOptions options, std::string where = "model");

  // x: one value per model FAP column (NaN = unavailable), in FAPU.
  // Throws std::invalid_argument when x has the wrong size, InputError
  // when the model has no cells at the requested intensity or x holds an
  // infinite value. Intensity none (a sample labelled neutral) is scored
  // as unknown: a label that only the neutral class has must not tell the
  // classifier the answer.
  Prediction Classify(const Eigen::VectorXd& x, Gender gender, Intensity intensity) const;

  // Many samples at once (rows of X, one column per model FAP), all of one
  // gender and intensity: the same results as Classify row by row. `out`
  // is resized to X.rows().
  void ClassifyBatch(const SampleMatrix& X, Gender gender, Intensity intensity, std::vector<Prediction>& out) const;
  // Only the most probable emotion of each row (what scikit-learn's predict gives).
  std::vector<Emotion> PredictBatch(const SampleMatrix& X, Gender gender, Intensity intensity) const;

  Covariance covariance() const { return observation_->covariance(); }
  std::string Description() const { return observation_->Description(); }
  const ClassConditional& observation() const { return *observation_; }
  const std::vector<Emotion>& classes() const { return classes_; }
  // True when the model has a cell of intensity i with usable statistics (2 or more samples, or imported).
  bool UsableIntensity(Intensity i) const { return fapbayes::UsableIntensity(model_, i); }

  const Model& model() const { return model_; }
  const ClassifierOptions& options() const { return options_; }
  double log_prior(Emotion e) const { return log_prior_[static_cast<std::size_t>(e)]; }
  // log weight of intensity i (mild or strong) in the mixture of class e; -inf where e has no cell there.
  double LogIntensityWeight(Emotion e, Intensity i) const;

 private:
  struct Block;
  // The intensity to score at: none counts as unknown (see Classify).
  // Unknown becomes the model's only usable intensity when it has one and
  // every class's mixture weight there is 1: the same numbers, scored by
  // the observation model's faster path for a given intensity.
  Intensity AsGiven(Intensity i) const;
  // The intensities to score for a requested one (unknown: the model's
  // usable ones); throws InputError when the model has none of them.
  std::vector<Intensity> IntensitiesFor(Intensity intensity) const;
  // Joint log-likelihoods (with priors) of a block's rows into jll[c * ld + n]; see Block.
  void ScoreRows(const SampleMatrix& X, Eigen::Index r0, Eigen::Index rows, CellGender g, Intensity intensity, const std::vector<Intensity>& scored,
                 Block& b) const;
  // Turns the joint log-likelihoods (with the priors) of the classes,
  // jll[c * stride] in classes() order, into p's posteriors, log posteriors
  // and emotion; returns the best class. Throws InputError when no class
  // can score the sample.
  std::size_t Normalise(const double* jll, std::ptrdiff_t stride, Prediction& p) const;
  // The intensity predicted with class `best`: none for a class without
  // intensity (neutral), else the given intensity, or (unknown) the one
  // under which the class's weighted log-likelihood is higher.
  Intensity PredictedIntensity(std::size_t best, Intensity given, double mild, double strong) const {
    if (intensityless_[best]) return Intensity::kNone;
    return given != Intensity::kUnknown ? given : mild > strong ? Intensity::kMild : Intensity::kStrong;
  }
  void CheckColumns(Eigen::Index columns, const char* function) const;
  // Runs fn(r0, rows, block) over blocks of X's rows, on every core for large X.
  template <typename Fn>
  void ForBlocks(const SampleMatrix& X, Fn&& fn) const;

  Model model_;
  std::shared_ptr<const ClassConditional> observation_;
  ClassifierOptions options_;
  std::string where_;
  std::vector<Emotion> classes_;
  std::array<double, kNumEmotions> log_prior_{};
  std::vector<std::array<double, 2>> log_intensity_weight_;  // [class][mild, strong]
  std::vector<bool> intensityless_;                          // [class]: cells of intensity none only
  std::optional<Intensity> sole_intensity_;                   // see AsGiven
};

// The classifier that `options.covariance` names (or the model's default).
// Throws InputError (naming `where`) when the model cannot give it.
std::unique_ptr<Classifier> MakeClassifier(const Model& model, const ClassifierOptions& options, const std::string& where = "model");

// What a batch gives for each row: a prediction, or why there is none.
class RowPredictions {
 public:
  void Reset(std::size_t n) {
    predictions_.assign(n, Prediction{});
    errors_.assign(n, std::string());
  }
  std::size_t size() const { return errors_.size(); }
  bool ok(std::size_t k) const { return errors_[k].empty(); }
  // Throws std::logic_error for a row that failed: a failed row has no emotion.
  const Prediction& prediction(std::size_t k) const;
  const std::string& error(std::size_t k) const { return errors_[k]; }
  std::size_t failed() const;

  std::vector<Prediction>& mutable_predictions() { return predictions_; }
  void SetError(std::size_t k, std::string error) { errors_[k] = std::move(error); }

 private:
  std::vector<Prediction> predictions_;
  std::vector<std::string> errors_;
};

// One sample to classify: its FAP values (model columns) and labels.
struct ClassifierInput {
  const Eigen::VectorXd* values;
  Gender gender;
  Intensity intensity;
};

// Classifies samples of any genders and intensities: groups them by
// (gender, intensity) and classifies each group with ClassifyBatch. A
// group the model cannot classify (an intensity it lacks) fails row by row.
RowPredictions ClassifyMany(const Classifier& classifier, const std::vector<ClassifierInput>& samples);

// The column of an intensity in the classifiers' per-intensity arrays: 0 mild, 1 strong.
inline std::size_t IntensityIndex(Intensity i) { return i == Intensity::kMild ? 0 : 1; }

// log(sum(exp(v))) shifted by the maximum; -inf for an empty or all -inf v.
double LogSumExp(const Eigen::VectorXd& v);
double LogAddExp(double a, double b);

}  // namespace fapbayes

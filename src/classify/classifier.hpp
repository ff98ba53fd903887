// Gaussian Bayes classification of the six emotions (and the neutral class
// where the model has it) over FAP values (FAPU),
// with the model's cells as observation model (paper, section 5): one
// interface, two observation models.
//
//  - diagonal (classify/naive_bayes.hpp): the paper's naive Bayes, a
//    variance per class and FAP, FAPs independent;
//  - shared (classify/shared_covariance.hpp): one covariance per intensity
//    pooled over that intensity's cells, OAS-shrunk toward its diagonal,
//    because FAPs move together (left and right, inner and outer points).
//
// The statistics policy is the same for both (this file):
//  - class e at gender g and intensity i uses the (e, g, i) cell's mean of
//    a FAP when the model has it, else the (e, mixt, i) cell's (unknown
//    gender: mixt directly). Every command follows this rule;
//  - statistics from fewer than 2 samples are left out (as if absent);
//  - a class without intensity (neutral: cells of intensity none) uses its
//    cells at every intensity, and its predicted intensity is none;
//  - when no cell of class e has FAP f but another class's does (the "*"
//    of the paper's Table 2), class e uses a background for f shared by
//    every class that lacks it: the mean and variance of the equal-weight
//    mixture of the classes that have f. A FAP no class has is ignored;
//  - intensity unknown: p(x | e) = sum_i w_ei p(x | e, i), a mixture over
//    the intensities at which e has cells and the model has usable ones, weighted by the model's training
//    counts when it records them, equally otherwise. The predicted
//    intensity is the most probable one for the predicted emotion.
//    Intensity given: classes without a cell at that intensity are left out
//    (posterior 0);
//  - priors: uniform over the model's emotions by default; trained = the
//    model's training counts per emotion.
//
// Scoring is in log space: log p(e | x) = log P(e) + log p(x | e) minus the
// log-sum-exp over the classes, shifted by its maximum so nothing
// underflows. An unavailable value (NaN) is marginalised out exactly.
//
// Variance floor (documented, as scikit-learn's GaussianNB): every variance
// gets epsilon = var_smoothing * (the largest per-FAP variance of the
// pooled data of the cells in use), and at least 1e-12 FAPU^2, so log(0)
// and division by zero never happen.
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

#include "classify/sample_matrix.hpp"
#include "core/labels.hpp"
#include "model/covariance.hpp"
#include "model/model.hpp"

namespace fapbayes {

enum class Covariance { kDiagonal, kShared };
std::string_view Name(Covariance c);                        // diagonal, shared
std::optional<Covariance> ParseCovariance(std::string_view text);  // diagonal, shared

struct ClassifierOptions {
  // kSample: the cells' sample variances (n - 1); kMaximumLikelihood: m2 / n as scikit-learn.
  VarianceEstimate variance = VarianceEstimate::kSample;
  double var_smoothing = 1e-9;
  bool trained_priors = false;
  // nullopt: shared when the model has scatter matrices, else diagonal.
  std::optional<Covariance> covariance;
};

struct Prediction {
  Emotion emotion = Emotion::kAnger;
  Intensity intensity = Intensity::kUnknown;
  // Indexed by Emotion; emotions the model lacks have posterior 0 and log -inf.
  std::array<double, kNumEmotions> posterior{};
  std::array<double, kNumEmotions> log_posterior{};
};

class Classifier {
 public:
  virtual ~Classifier() = default;

  // x: one value per model FAP column (NaN = unavailable), in FAPU.
  // Throws std::invalid_argument when x has the wrong size, InputError
  // when the model has no cells at the requested intensity. Intensity none
  // (a sample labelled neutral) is scored as unknown: a label that only
  // the neutral class has must not tell the classifier the answer.
  Prediction Classify(const Eigen::VectorXd& x, Gender gender, Intensity intensity) const;

  // Many samples at once (rows of X, one column per model FAP), all of one
  // gender and intensity: the same results as Classify row by row. `out`
  // is resized to X.rows().
  virtual void ClassifyBatch(const SampleMatrix& X, Gender gender, Intensity intensity, std::vector<Prediction>& out) const = 0;
  // Only the most probable emotion of each row (what scikit-learn's predict gives).
  virtual std::vector<Emotion> PredictBatch(const SampleMatrix& X, Gender gender, Intensity intensity) const = 0;

  virtual Covariance covariance() const = 0;
  // "naive Bayes (diagonal covariance)", for reports.
  std::string Description() const;
  const std::vector<Emotion>& classes() const { return classes_; }
  // True when the model has a cell of intensity i with usable statistics (2 or more samples, or imported).
  bool UsableIntensity(Intensity i) const;

  const Model& model() const { return model_; }
  const ClassifierOptions& options() const { return options_; }
  double log_prior(Emotion e) const { return log_prior_[static_cast<std::size_t>(e)]; }

  // Per class (rows in classes() order) and FAP (columns), for one gender
  // and intensity: the means after fallbacks and background, the diagonal
  // variances with the floor, and which classes have cells there.
  struct Moments {
    Eigen::MatrixXd mean, variance;
    Eigen::MatrixXd used;        // 1 where the FAP counts for the class, 0 where ignored
    std::vector<bool> has_class;
    double epsilon = 0;          // the variance floor added
  };
  Moments ClassMoments(CellGender g, Intensity i) const;

 protected:
  // Throws InputError (naming `where`) when the model has no usable cell,
  // or when trained priors are asked of a model without counts.
  Classifier(const Model& model, ClassifierOptions options, std::string where);

  // log p(x | class, g, i) per class (classes() order); -inf for classes
  // without cells there. x may hold NaN (marginalised out).
  virtual Eigen::VectorXd LogLikelihoods(CellGender g, Intensity i, const Eigen::VectorXd& x) const = 0;

  // Turns the joint log-likelihoods (with the priors) of the classes,
  // jll[c * stride] in classes() order, into p's posteriors, log posteriors
  // and emotion; returns the best class. Throws InputError when no class
  // can score the sample. The caller sets p.intensity (PredictedIntensity).
  std::size_t Normalise(const double* jll, std::ptrdiff_t stride, Prediction& p) const;
  // The intensity to score at: none counts as unknown (see Classify).
  // Unknown becomes the model's only usable intensity when it has one and
  // every class's mixture weight there is 1: the same numbers, scored by
  // the batch kernels' faster path for a given intensity.
  Intensity AsGiven(Intensity i) const {
    if (i == Intensity::kNone) i = Intensity::kUnknown;
    return i == Intensity::kUnknown && sole_intensity_ ? *sole_intensity_ : i;
  }
  // The intensity predicted with class `best`: none for a class without
  // intensity (neutral), else the given intensity, or (unknown) the one
  // under which the class's weighted log-likelihood is higher.
  Intensity PredictedIntensity(std::size_t best, Intensity given, double mild, double strong) const {
    if (intensityless_[best]) return Intensity::kNone;
    return given != Intensity::kUnknown ? given : mild > strong ? Intensity::kMild : Intensity::kStrong;
  }
  // The cell of class e at gender g that serves intensity i: (e, g, i), or
  // (e, g, none) for the neutral class; nullptr when the model has neither.
  const Model::Cell* ClassCell(Emotion e, CellGender g, Intensity i) const;
  // The intensities to score for a requested one (unknown: the model's
  // usable ones); throws InputError when the model has none of them.
  std::vector<Intensity> IntensitiesFor(Intensity intensity) const;
  // log weight of intensity k (0 mild, 1 strong) in class c's mixture.
  double log_intensity_weight(std::size_t c, std::size_t k) const { return log_intensity_weight_[c][k]; }
  const std::string& where() const { return where_; }
  void CheckColumns(Eigen::Index columns, const char* function) const;

 private:
  Model model_;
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

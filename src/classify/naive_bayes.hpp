// Gaussian naive-Bayes classifier of the six emotions over FAP values, with
// the model's cells as observation model (paper, section 5 and ref. [11]).
//
// Scoring is in log space: log p(e | x) = log P(e) + sum_f log N(x_f; m, v)
// - log-sum-exp over the classes, the log-sum-exp shifted by its maximum so
// nothing underflows (500 FAPs whose densities multiply to 0 in doubles
// still rank and normalise correctly).
//
// Choice of statistics for class e, FAP f, for a sample of gender g and
// intensity i:
//  - the (e, g, i) cell's statistics of f when the model has them, else the
//    (e, mixt, i) cell's (unknown gender: mixt directly);
//  - statistics from fewer than 2 samples are left out (as if absent);
//  - when no cell of class e has f but another class's does (the "*" of
//    the paper's Table 2), class e uses a background density for f shared by
//    every class that lacks it: the Gaussian with the mean and variance of the
//    equal-weight mixture of the classes that have f. So f neither favours
//    nor penalises the classes without it; only FAPs where classes differ
//    decide. A FAP no class has is ignored. An unavailable value (NaN) is
//    left out (exact marginalisation in naive Bayes).
//  - Intensity unknown: a mixture over the intensities at which class e has
//    cells, weighted by the model's training counts when it records them,
//    equally otherwise. The predicted intensity is the most probable one
//    for the predicted emotion. Intensity given: classes without a cell at
//    that intensity are left out (posterior 0).
//
// Variance: by default the cell's sample variance sd^2 (the paper's sd);
// VarianceEstimate::kMaximumLikelihood uses m2 / n as scikit-learn does.
// Variance floor (documented, as in scikit-learn's GaussianNB): every
// variance gets epsilon = var_smoothing * (the largest per-FAP variance of
// the pooled data of the cells in use), and at least 1e-12 FAPU^2, so
// log(0) and division by zero never happen.
//
// Priors: uniform over the model's emotions by default; trained = the
// model's training counts per emotion.
#pragma once

#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/labels.hpp"
#include "model/model.hpp"

namespace fapbayes {

enum class VarianceEstimate { kSample, kMaximumLikelihood };

struct ClassifierOptions {
  VarianceEstimate variance = VarianceEstimate::kSample;
  double var_smoothing = 1e-9;
  bool trained_priors = false;
};

struct Prediction {
  Emotion emotion = Emotion::kAnger;
  Intensity intensity = Intensity::kUnknown;
  // Indexed by Emotion; emotions the model lacks have posterior 0 and log -inf.
  std::array<double, kNumEmotions> posterior{};
  std::array<double, kNumEmotions> log_posterior{};
};

class GaussianNaiveBayes {
 public:
  // Throws InputError (naming `where`) when the model has no usable cell,
  // or when trained priors are asked of a model without counts.
  GaussianNaiveBayes(const Model& model, ClassifierOptions options, const std::string& where = "model");

  // x: one value per model FAP column (NaN = unavailable), in FAPU.
  // Throws std::invalid_argument when x has the wrong size, InputError
  // when the model has no cells at the requested intensity.
  Prediction Classify(const Eigen::VectorXd& x, Gender gender, Intensity intensity) const;

  // Many samples at once (rows of X, one column per model FAP), all of one
  // gender and intensity: the same results as Classify row by row, computed
  // by a kernel over tiles of rows (log-likelihoods as
  // constant + sum_f x_f (lin + x_f quad)). Rows with unavailable values (NaN) go through
  // Classify. `out` is resized to X.rows().
  void ClassifyBatch(const Eigen::MatrixXd& X, Gender gender, Intensity intensity, std::vector<Prediction>& out) const;

  // Only the most probable emotion of each row (what scikit-learn's predict
  // gives): the joint log-likelihoods and their arg-max, no normalisation.
  // Rows with unavailable values go through Classify.
  std::vector<Emotion> PredictBatch(const Eigen::MatrixXd& X, Gender gender, Intensity intensity) const;

  const std::vector<Emotion>& classes() const { return classes_; }
  const Model& model() const { return model_; }

  // The Gaussian used for class e (after fallbacks, background and floor)
  // at a gender and intensity (mild or strong): per FAP mean and variance.
  struct Gaussians {
    Eigen::VectorXd mean, variance;
  };
  Gaussians ClassGaussians(Emotion e, Gender gender, Intensity intensity) const;
  double log_prior(Emotion e) const { return log_prior_[static_cast<std::size_t>(e)]; }

 private:
  // Per class (rows, in classes_ order) and FAP (columns), for one gender and intensity.
  struct Table {
    Eigen::MatrixXd mean, inv_var, log_norm;  // log_norm = -0.5 log(2 pi var)
    Eigen::VectorXd log_norm_sum;             // per class, over every FAP used
    Eigen::MatrixXd used;                     // 1 where the FAP counts, 0 where ignored
    std::vector<bool> has_class;              // class has a cell at this intensity
    // For batches: the log-likelihood of class c is
    // constant[c] + sum_f x_f * (lin(c, f) + x_f * quad(c, f)), with
    // quad = -0.5 inv_var and lin = mean * inv_var where used (0 elsewhere).
    // coef holds them per FAP for kMaxClasses class slots: coef[f][0][c] =
    // quad, coef[f][1][c] = lin; slots past the model's classes are 0 with
    // constant -inf, as are classes without cells.
    std::vector<double> coef;
    std::array<double, kNumEmotions> constant{};
  };
  struct Tile;
  const Table& TableFor(CellGender g, Intensity i) const;
  Table BuildTable(CellGender g, Intensity i) const;
  // Log-likelihood of x for every class; -inf for classes without cells.
  Eigen::VectorXd LogLikelihoods(const Table& t, const Eigen::VectorXd& x) const;
  // Joint log-likelihoods (with the priors) of rows [r0, r0 + tile size)
  // of X into `tile`; per intensity, the weighted log-likelihoods too.
  void ScoreTile(const Eigen::MatrixXd& X, Eigen::Index r0, Gender gender, Intensity intensity, Tile& tile) const;

  Model model_;
  ClassifierOptions options_;
  std::string where_;
  std::vector<Emotion> classes_;
  std::array<double, kNumEmotions> log_prior_{};
  std::map<std::pair<CellGender, Intensity>, Table> tables_;
  // log weight of each intensity in the mixture, per class row: [class][mild, strong]
  std::vector<std::array<double, 2>> log_intensity_weight_;
};

// Classifies samples of any genders and intensities: groups them by
// (gender, intensity) and classifies each group with ClassifyBatch. x[k] has
// one value per model FAP column. An InputError for a sample (the model
// lacks its intensity) leaves out[k] unset and is recorded in failed[k].
void ClassifyMany(const GaussianNaiveBayes& nb, const std::vector<const Eigen::VectorXd*>& x, const std::vector<Gender>& genders,
                  const std::vector<Intensity>& intensities, std::vector<Prediction>& out, std::vector<std::string>& failed);

// log(sum(exp(v))) shifted by the maximum; -inf for an empty or all -inf v.
double LogSumExp(const Eigen::VectorXd& v);

}  // namespace fapbayes

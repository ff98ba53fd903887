// The diagonal observation model: Gaussian naive Bayes, the paper's (section
// 5 and ref. [11]). Statistics policy, priors, intensity mixture and floor:
// classify/classifier.hpp.
//
// log p(x | e) = sum_f log N(x_f; m_ef, v_ef) over the FAPs used, each FAP
// independent; an unavailable value (NaN) is left out (exact
// marginalisation). Variance: the cell's sample variance sd^2 (the paper's
// sd) or, with VarianceEstimate::kMaximumLikelihood, m2 / n as
// scikit-learn's GaussianNB; plus the floor.
//
// Batches: the log-likelihood of class c is constant[c] + sum_f x_f (lin_cf
// + x_f quad_cf), computed by a kernel over tiles of 8 rows
// (classify/nb_kernel.hpp); rows with a non-finite value go through Classify.
//
// Thread safety: as Classifier (immutable once constructed).
#pragma once

#include <map>

#include "classify/classifier.hpp"

namespace fapbayes {

class GaussianNaiveBayes : public Classifier {
 public:
  // Throws InputError (naming `where`) when the model has no usable cell,
  // or when trained priors are asked of a model without counts.
  GaussianNaiveBayes(const Model& model, ClassifierOptions options, const std::string& where = "model");

  void ClassifyBatch(const SampleMatrix& X, Gender gender, Intensity intensity, std::vector<Prediction>& out) const override;
  std::vector<Emotion> PredictBatch(const SampleMatrix& X, Gender gender, Intensity intensity) const override;
  Covariance covariance() const override { return Covariance::kDiagonal; }

  // The Gaussian used for class e (after fallbacks, background and floor)
  // at a gender and intensity (mild or strong): per FAP mean and variance.
  struct Gaussians {
    Eigen::VectorXd mean, variance;
  };
  Gaussians ClassGaussians(Emotion e, Gender gender, Intensity intensity) const;

 protected:
  Eigen::VectorXd LogLikelihoods(CellGender g, Intensity i, const Eigen::VectorXd& x) const override;

 private:
  // Per class (rows, in classes() order) and FAP (columns), for one gender and intensity.
  struct Table {
    Eigen::MatrixXd mean, inv_var, log_norm;  // log_norm = -0.5 log(2 pi var)
    Eigen::VectorXd log_norm_sum;             // per class, over every FAP used
    Eigen::MatrixXd used;                     // 1 where the FAP counts, 0 where ignored
    std::vector<bool> has_class;              // class has a cell at this intensity
    // For batches: quad = -0.5 inv_var and lin = mean * inv_var where used
    // (0 elsewhere), per FAP for nb_kernel::kMaxClasses class slots:
    // coef[f][0][c] = quad, coef[f][1][c] = lin; slots past the model's
    // classes are 0 with constant -inf, as are classes without cells.
    std::vector<double> coef;
    std::array<double, kNumEmotions> constant{};
  };
  struct Tile;
  const Table& TableFor(CellGender g, Intensity i) const;
  Table BuildTable(CellGender g, Intensity i) const;
  // Joint log-likelihoods (with the priors) of rows [r0, r0 + tile size)
  // of X into `tile`; per intensity, the weighted log-likelihoods too.
  void ScoreTile(const SampleMatrix& X, Eigen::Index r0, Gender gender, Intensity intensity, Tile& tile) const;

  std::map<std::pair<CellGender, Intensity>, Table> tables_;
};

}  // namespace fapbayes

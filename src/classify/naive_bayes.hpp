// The diagonal observation model: Gaussian naive Bayes, the paper's (section
// 5 and ref. [11]). Statistics policy and floor: classify/class_conditional.hpp;
// priors, intensity mixture and batches: classify/classifier.hpp.
//
// log p(x | e) = sum_f log N(x_f; m_ef, v_ef) over the FAPs used, each FAP
// independent; an unavailable value (NaN) is left out (exact
// marginalisation). Variance: the cell's sample variance sd^2 (the paper's
// sd) or, with VarianceEstimate::kMaximumLikelihood, m2 / n as
// scikit-learn's GaussianNB; plus the floor.
//
// Blocks: the log-likelihood of class c is constant[c] + sum_f x_f (lin_cf
// + x_f quad_cf), computed by a kernel over 8 rows at a time
// (classify/nb_kernel.hpp).
//
// Thread safety: immutable once constructed.
#pragma once

#include <map>

#include "classify/class_conditional.hpp"
#include "classify/classifier.hpp"

namespace fapbayes {

class DiagonalGaussians final : public ClassConditional {
 public:
  // Tables for every cell gender at every intensity the model can score (UsableIntensity).
  DiagonalGaussians(const Model& model, const ClassifierOptions& options);

  Covariance covariance() const override { return Covariance::kDiagonal; }
  std::string Description() const override { return "Gaussian naive Bayes (diagonal covariance)"; }
  Eigen::VectorXd LogLikelihoods(CellGender g, Intensity i, const Eigen::VectorXd& x) const override;
  void ScoreBlock(const SampleMatrix& X, Eigen::Index r0, Eigen::Index rows, CellGender g, Intensity i, bool common_dropped, const double* offset,
                  double* out, Eigen::Index ld) const override;

  // The Gaussian used for class e (after fallbacks, background and floor)
  // at a gender and intensity (mild or strong): per FAP mean and variance.
  // Throws std::invalid_argument for a class or intensity without a table.
  struct Gaussians {
    Eigen::VectorXd mean, variance;
  };
  Gaussians ClassGaussians(Emotion e, Gender gender, Intensity intensity) const;

 private:
  // Per class (rows, in classes order) and FAP (columns), for one gender and intensity.
  struct Table {
    Eigen::MatrixXd mean, inv_var, log_norm;  // log_norm = -0.5 log(2 pi var)
    Eigen::VectorXd log_norm_sum;             // per class, over every FAP used
    Eigen::MatrixXd used;                     // 1 where the FAP counts, 0 where ignored
    std::vector<bool> has_class;              // class has a cell at this intensity
    // For blocks: quad = -0.5 inv_var and lin = mean * inv_var where used
    // (0 elsewhere), per FAP for nb_kernel::kMaxClasses class slots:
    // coef[f][0][c] = quad, coef[f][1][c] = lin; slots past the model's
    // classes are 0 with constant -inf, as are classes without cells.
    std::vector<double> coef;
    std::array<double, kNumEmotions> constant{};
  };
  const Table& TableFor(CellGender g, Intensity i) const;
  Table BuildTable(const Model& model, const ClassifierOptions& options, CellGender g, Intensity i) const;

  std::vector<Emotion> classes_;
  std::map<std::pair<CellGender, Intensity>, Table> tables_;
};

// The classifier with the diagonal observation model.
class GaussianNaiveBayes final : public Classifier {
 public:
  // Throws InputError (naming `where`) when the model has no usable cell,
  // or when trained priors are asked of a model without counts.
  GaussianNaiveBayes(const Model& model, ClassifierOptions options, const std::string& where = "model")
      : Classifier(model, std::make_shared<DiagonalGaussians>(model, options), options, where) {}
  const DiagonalGaussians& gaussians() const { return static_cast<const DiagonalGaussians&>(observation()); }
  DiagonalGaussians::Gaussians ClassGaussians(Emotion e, Gender gender, Intensity intensity) const { return gaussians().ClassGaussians(e, gender, intensity); }
};

}  // namespace fapbayes

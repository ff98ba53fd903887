// The shared-covariance observation model: for each intensity, one
// covariance pooled over that intensity's cells and shared by every class
// (a linear discriminant per intensity), because FAPs move together (left
// and right lip corners correlate at 0.93 within an emotion in CK+; a
// diagonal model counts such evidence twice). Statistics policy and floor:
// classify/class_conditional.hpp; priors, intensity mixture and batches:
// classify/classifier.hpp.
//
// For intensity i (mild or strong), with the model's mixt cells of that
// intensity, and of intensity none (the neutral class, which is compared
// with the others at every intensity), that have a scatter matrix and
// n >= 2 (every sample counted once, whatever its gender):
//   Sigma   = sum of their scatter matrices / (sum of n - number of cells)
//             (sample; VarianceEstimate::kMaximumLikelihood: / sum of n),
//   + the variance floor epsilon of the policy on the diagonal,
//   R       = D^-1 Sigma D^-1, D = diag(sqrt(diag Sigma)) (correlations),
//   rho     = OAS shrinkage of R toward the identity in scikit-learn's form
//             (sklearn.covariance.oas: the estimator of Chen, Wiesel, Eldar
//             and Hero, IEEE TSP 2010, without its 2/p terms in numerator
//             and denominator), with p FAPs and n = sum n - cells:
//             alpha = mean of the squared entries of R,
//             rho = min(1, (alpha + 1) / ((n + 1) (alpha - 1/p))),
//   Sigma_s = D ((1 - rho) R + rho I) D, Cholesky once, log-determinant from it.
// The class means are the policy's (gender cells, mixt fallback, background
// mean for a FAP a class lacks: its covariance is Sigma_s like every other
// FAP's; a model with scatter matrices has every FAP in every cell, so this
// only arises for cells with fewer than 2 samples).
//
// log p(x | e, i) = log N(x; m_e,i, Sigma_s,i); an unavailable value (NaN)
// is marginalised exactly: the sub-vector and the sub-matrix of the
// observed FAPs. Blocks whose common term may be dropped (one intensity)
// need only the linear discriminants w = Sigma_s^-1 m, b = -m^T Sigma_s^-1
// m / 2 (the quadratic term is common to the classes and cancels), scored by
// a kernel of 8 rows at a time; full log-likelihoods (an unknown intensity:
// a mixture of two Gaussians per class) whiten the block (y = L^-1 x) and
// score every class with one matrix product.
//
// Thread safety: immutable once constructed.
#pragma once

#include <map>

#include "classify/class_conditional.hpp"
#include "classify/classifier.hpp"
#include "model/covariance.hpp"

namespace fapbayes {

class SharedGaussians final : public ClassConditional {
 public:
  // Throws InputError (naming `where`) when the model has no scatter
  // matrices, or none at an intensity it has cells of.
  SharedGaussians(const Model& model, const ClassifierOptions& options, const std::string& where = "model");

  Covariance covariance() const override { return Covariance::kShared; }
  std::string Description() const override { return "Gaussian Bayes, one covariance per intensity shared by the classes (OAS-shrunk)"; }
  Eigen::VectorXd LogLikelihoods(CellGender g, Intensity i, const Eigen::VectorXd& x) const override;
  void ScoreBlock(const SampleMatrix& X, Eigen::Index r0, Eigen::Index rows, CellGender g, Intensity i, bool common_dropped, const double* offset,
                  double* out, Eigen::Index ld) const override;

  // The shrunk covariance of an intensity (FAPU^2) and its OAS coefficient;
  // std::invalid_argument for an intensity without one.
  const Eigen::MatrixXd& SharedCovarianceOf(Intensity i) const { return GaussianFor(i).sigma; }
  double ShrinkageOf(Intensity i) const { return GaussianFor(i).shrinkage; }
  // Class means (rows in classes order) at a gender and intensity.
  const Eigen::MatrixXd& ClassMeans(Gender gender, Intensity i) const { return TableFor(ToCellGender(gender), i).mean; }

 private:
  struct Gaussian {  // per intensity
    Eigen::MatrixXd sigma;     // Sigma_s
    Eigen::MatrixXd lower;     // L, Sigma_s = L L^T
    Eigen::MatrixXd whiten_t;  // (L^-1)^T: Y = X whiten_t
    double log_det = 0, shrinkage = 0;
  };
  struct Table {  // per gender and intensity
    Eigen::MatrixXd mean;          // C x F
    Eigen::MatrixXd u;             // F x C: L^-1 m_c
    Eigen::MatrixXd w;             // F x C: Sigma_s^-1 m_c
    Eigen::RowVectorXd constant;   // -|u_c|^2 / 2 - log det / 2 - F log(2 pi) / 2; -inf without the class
    Eigen::RowVectorXd bias;       // -|u_c|^2 / 2; -inf without the class
    std::vector<double> w_slots;   // w per FAP for the kernel's class slots: [f * kMaxClasses + c], 0 past the classes
    std::vector<double> w_rows;    // the same for the row-major kernel: [f * kRowSlots + c]
    std::vector<bool> has_class;
  };
  const Gaussian& GaussianFor(Intensity i) const;
  const Table& TableFor(CellGender g, Intensity i) const;

  Eigen::Index num_classes_ = 0;
  std::map<Intensity, Gaussian> gaussians_;
  std::map<std::pair<CellGender, Intensity>, Table> tables_;
};

// The classifier with the shared-covariance observation model.
class SharedCovarianceBayes final : public Classifier {
 public:
  // Throws InputError (naming `where`) as SharedGaussians and Classifier.
  SharedCovarianceBayes(const Model& model, ClassifierOptions options, const std::string& where = "model")
      : Classifier(model, std::make_shared<SharedGaussians>(model, options, where), options, where) {}
  const SharedGaussians& gaussians() const { return static_cast<const SharedGaussians&>(observation()); }
  const Eigen::MatrixXd& SharedCovarianceOf(Intensity i) const { return gaussians().SharedCovarianceOf(i); }
  double ShrinkageOf(Intensity i) const { return gaussians().ShrinkageOf(i); }
  const Eigen::MatrixXd& ClassMeans(Gender gender, Intensity i) const { return gaussians().ClassMeans(gender, i); }
};

}  // namespace fapbayes

// The shared-covariance observation model: for each intensity, one
// covariance pooled over that intensity's cells and shared by every class
// (a linear discriminant per intensity), because FAPs move together (left
// and right lip corners correlate at 0.93 within an emotion in CK+; a
// diagonal model counts such evidence twice). Statistics policy, priors,
// intensity mixture and floor: classify/classifier.hpp.
//
// For intensity i (mild or strong), with the model's mixt cells of that
// intensity, and of intensity none (the neutral class, which is compared
// with the others at every intensity), that have a scatter matrix and
// n >= 2 (every sample counted once, whatever its gender):
//   Sigma   = sum of their scatter matrices / (sum of n - number of cells)
//             (sample; VarianceEstimate::kMaximumLikelihood: / sum of n),
//   + the variance floor epsilon of the policy on the diagonal,
//   R       = D^-1 Sigma D^-1, D = diag(sqrt(diag Sigma)) (correlations),
//   rho     = OAS shrinkage (Chen, Wiesel, Eldar and Hero, IEEE TSP 2010)
//             of R toward the identity, with p FAPs and n = sum n - cells:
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
// observed FAPs. Batches of one intensity need only the linear
// discriminants w = Sigma_s^-1 m, b = -m^T Sigma_s^-1 m / 2 + log prior (the
// quadratic term is common to the classes and cancels), scored by a kernel
// of 8 rows at a time on every core; an unknown intensity (a mixture of two
// Gaussians per class) whitens each block (y = L^-1 x) and scores every
// class with one matrix product.
//
// Thread safety: as Classifier (immutable once constructed).
#pragma once

#include <map>

#include "classify/classifier.hpp"
#include "model/covariance.hpp"

namespace fapbayes {

class SharedCovarianceBayes : public Classifier {
 public:
  // Throws InputError (naming `where`) when the model has no scatter
  // matrices, or none at an intensity it has cells of.
  SharedCovarianceBayes(const Model& model, ClassifierOptions options, const std::string& where = "model");

  void ClassifyBatch(const SampleMatrix& X, Gender gender, Intensity intensity, std::vector<Prediction>& out) const override;
  std::vector<Emotion> PredictBatch(const SampleMatrix& X, Gender gender, Intensity intensity) const override;
  Covariance covariance() const override { return Covariance::kShared; }

  // The shrunk covariance of an intensity (FAPU^2) and its OAS coefficient.
  const Eigen::MatrixXd& SharedCovarianceOf(Intensity i) const { return GaussianFor(i).sigma; }
  double ShrinkageOf(Intensity i) const { return GaussianFor(i).shrinkage; }
  // Class means (rows in classes() order) at a gender and intensity.
  const Eigen::MatrixXd& ClassMeans(Gender gender, Intensity i) const { return TableFor(ToCellGender(gender), i).mean; }

 protected:
  Eigen::VectorXd LogLikelihoods(CellGender g, Intensity i, const Eigen::VectorXd& x) const override;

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
  // Per class and intensity k, the weighted log-likelihoods of rows
  // [r0, r0 + rows) into ll[k] (rows x C); which intensities were scored.
  void ScoreBlock(const SampleMatrix& X, Eigen::Index r0, Eigen::Index rows, CellGender g, Intensity intensity,
                  std::array<Eigen::MatrixXd, 2>& ll, std::array<bool, 2>& scored) const;

  // Linear discriminants (with the priors) of every row of X, 8 rows at a
  // time on every core: emit(n0, lanes, acc, bad) for rows n0 .. n0 + lanes
  // with acc[c][n] the score of class c for row n0 + n; bad[n] is NaN for
  // rows with a NaN or infinite value.
  // (A template defined in the .cpp, its only user: emit is inlined in the row loop.)
  template <typename Emit>
  void LinearScores(const SampleMatrix& X, const Table& t, Emit&& emit) const;

  std::map<Intensity, Gaussian> gaussians_;
  std::map<std::pair<CellGender, Intensity>, Table> tables_;
};

}  // namespace fapbayes

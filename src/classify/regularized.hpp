// Regularised discriminant analysis (Friedman, JASA 1989, his first
// parameter): each class with a covariance of its own, shrunk toward the
// shared one. For class e at gender g and intensity i:
//
//   Sigma_e(alpha) = (1 - alpha) S_e / (n_e - 1) + alpha Sigma_s,i
//
// where S_e is the scatter matrix of the class's cell (the (e, g, i) cell
// when it has one, else the mixt cell of e at i, as the policy's means;
// the neutral class: its cell of intensity none), n_e its samples, and
// Sigma_s,i the shared model's OAS-shrunk pooled covariance of the
// intensity, floor included (classify/shared_covariance.hpp). alpha = 1 is
// the shared model exactly; smaller alpha lets each emotion have its own
// shape (joy's FAPs move together otherwise than sadness's). alpha is in
// (0, 1] so that Sigma_e is positive definite whatever n_e; a class whose
// cell has no scatter matrix or fewer than 2 samples takes Sigma_s
// (alpha 1). The class means are the policy's, as the shared model's.
//
// log p(x | e, g, i) = log N(x; m_e, Sigma_e(alpha)); an unavailable value
// is marginalised exactly (the observed sub-vector and sub-matrix).
// Units: FAPU. Thread safety: immutable once constructed.
#pragma once

#include <map>
#include <utility>
#include <vector>

#include "classify/class_conditional.hpp"
#include "classify/shared_covariance.hpp"

namespace fapbayes {

class RegularizedGaussians final : public ClassConditional {
 public:
  // Throws InputError (naming `where`) as SharedGaussians does, and
  // std::invalid_argument for alpha outside (0, 1].
  RegularizedGaussians(const Model& model, const ClassifierOptions& options, const std::string& where = "model");
  Covariance covariance() const override { return Covariance::kRda; }
  std::string Description() const override;
  Eigen::VectorXd LogLikelihoods(CellGender g, Intensity i, const Eigen::VectorXd& x) const override;
  void ScoreBlock(const SampleMatrix& X, Eigen::Index r0, Eigen::Index rows, CellGender g, Intensity i, bool common_dropped, const double* offset,
                  double* out, Eigen::Index ld) const override;
  // Sigma_e(alpha) of class c (model.Emotions() order) at a gender and intensity (FAPU^2);
  // std::invalid_argument for one without tables.
  const Eigen::MatrixXd& ClassCovariance(CellGender g, Intensity i, std::size_t c) const { return TableFor(g, i).at(c).sigma; }

 private:
  struct Class {
    bool has = false;
    Eigen::VectorXd mean;
    Eigen::MatrixXd sigma, lower;  // Sigma_e(alpha) = L L^T
    double constant = 0;           // -log det / 2 - F log(2 pi) / 2
  };
  const std::vector<Class>& TableFor(CellGender g, Intensity i) const;
  double alpha_;
  std::map<std::pair<CellGender, Intensity>, std::vector<Class>> tables_;
};

}  // namespace fapbayes

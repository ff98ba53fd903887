// The covariance shared by the cells of one intensity: pooled scatter
// matrices, OAS shrinkage toward the diagonal (the recipe in
// classify/shared_covariance.hpp). Used by the shared-covariance classifier
// and by synthesis, so both draw and score with the same matrix.
// Units: FAPU^2. Pure functions, safe on any thread.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "model/model.hpp"

namespace fapbayes {

enum class VarianceEstimate { kSample, kMaximumLikelihood };

// The pooled within-cell covariance of one intensity, before floor and
// shrinkage: the mixt cells of that intensity and of intensity none (the
// neutral class, scored at every intensity), so that one covariance serves
// all the classes compared.
struct PooledCovariance {
  Eigen::MatrixXd covariance;  // F x F, FAPU^2
  double samples = 0;          // sum of the cells' n
  double dof = 0;              // sum of n - number of cells
  std::vector<CellKey> cells;
};
// Throws InputError (naming `where`) when the model has no scatter matrix
// at that intensity.
PooledCovariance PoolCovariance(const Model& model, Intensity i, VarianceEstimate variance, const std::string& where);
// OAS coefficient of a correlation matrix (unit diagonal) estimated with n degrees of freedom.
double OasShrinkage(const Eigen::MatrixXd& correlation, double n);
// Sigma_s and rho of the header's recipe; `epsilon` is added to the diagonal first.
struct ShrunkCovariance {
  Eigen::MatrixXd covariance;
  double shrinkage = 0;
};
ShrunkCovariance ShrinkCovariance(const PooledCovariance& pooled, double epsilon);
// The lower Cholesky factor of PoolCovariance (sample) shrunk by
// ShrinkCovariance without a floor: the covariance that synthesis draws
// from. Throws InputError (naming `where`) when it is not positive definite.
Eigen::MatrixXd SharedCovarianceFactor(const Model& model, Intensity i, const std::string& where);

}  // namespace fapbayes

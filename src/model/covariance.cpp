#include "model/covariance.hpp"

#include <cmath>

#include <Eigen/Cholesky>

#include "core/error.hpp"

namespace fapbayes {

PooledCovariance PoolCovariance(const Model& model, Intensity i, VarianceEstimate variance, const std::string& where) {
  PooledCovariance p;
  p.covariance = Eigen::MatrixXd::Zero(model.num_faps(), model.num_faps());
  for (const auto& [key, cell] : model.cells()) {
    const Eigen::MatrixXd* S = model.FindScatter(key);
    const double n = model.CellCount(key);
    if (!S || !PooledAt(key, i) || n < 2) continue;
    p.covariance += *S;
    p.samples += n;
    p.dof += n - 1;
    p.cells.push_back(key);
  }
  if (p.cells.empty()) {
    throw InputError(where, "the model has no scatter matrices of " + std::string(Name(i)) +
                                " mixt cells with 2 or more samples: its statistics are per FAP only, for the diagonal covariance");
  }
  p.covariance /= variance == VarianceEstimate::kMaximumLikelihood ? p.samples : p.dof;
  return p;
}

double OasShrinkage(const Eigen::MatrixXd& correlation, double n) {
  const double p = static_cast<double>(correlation.rows());
  const double alpha = correlation.array().square().mean();
  const double den = (n + 1) * (alpha - 1 / p);
  return den <= 0 ? 1.0 : std::min(1.0, (alpha + 1) / den);
}

ShrunkCovariance ShrinkCovariance(const PooledCovariance& pooled, double epsilon) {
  Eigen::MatrixXd sigma = pooled.covariance;
  sigma.diagonal().array() += epsilon;
  const Eigen::VectorXd d = sigma.diagonal().cwiseSqrt();
  const Eigen::VectorXd inv_d = d.cwiseInverse();
  Eigen::MatrixXd R = inv_d.asDiagonal() * sigma * inv_d.asDiagonal();
  R.diagonal().setOnes();
  ShrunkCovariance out;
  out.shrinkage = OasShrinkage(R, pooled.dof);
  Eigen::MatrixXd shrunk = (1 - out.shrinkage) * R;
  shrunk.diagonal().array() += out.shrinkage;
  out.covariance = d.asDiagonal() * shrunk * d.asDiagonal();
  return out;
}

Eigen::MatrixXd SharedCovarianceFactor(const Model& model, Intensity i, const std::string& where) {
  const ShrunkCovariance s = ShrinkCovariance(PoolCovariance(model, i, VarianceEstimate::kSample, where), 0.0);
  const Eigen::LLT<Eigen::MatrixXd> llt(s.covariance);
  if (llt.info() != Eigen::Success) throw InputError(where, "the shrunk " + std::string(Name(i)) + " covariance is not positive definite (Cholesky failed)");
  return llt.matrixL();
}

}  // namespace fapbayes

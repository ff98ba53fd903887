#include "classify/shared_covariance.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/Cholesky>

#include "classify/nb_kernel.hpp"
#include "core/error.hpp"

namespace fapbayes {

namespace {
constexpr double kNegInf = -std::numeric_limits<double>::infinity();
const double kLog2Pi = std::log(2.0 * M_PI);
}  // namespace

SharedGaussians::SharedGaussians(const Model& model, const ClassifierOptions& options, const std::string& where)
    : num_classes_(static_cast<Eigen::Index>(model.Emotions().size())) {
  if (!model.has_scatter()) {
    throw InputError(where, "the model has no scatter matrices (per-FAP statistics only): it supports the diagonal covariance, not the shared one");
  }
  if (num_classes_ > nb_kernel::kMaxClasses) throw std::invalid_argument("SharedGaussians: more classes than the kernel's slots");
  const std::vector<Emotion> classes = model.Emotions();
  const Eigen::Index F = model.num_faps();
  for (Intensity i : kCellIntensities) {
    if (!UsableIntensity(model, i)) continue;
    const PooledCovariance pooled = PoolCovariance(model, i, options.variance, where);
    const ShrunkCovariance shrunk = ShrinkCovariance(pooled, ClassMoments(model, classes, options, CellGender::kMixt, i).epsilon);
    Gaussian gauss;
    gauss.sigma = shrunk.covariance;
    gauss.shrinkage = shrunk.shrinkage;
    const Eigen::LLT<Eigen::MatrixXd> llt(gauss.sigma);
    if (llt.info() != Eigen::Success) {
      throw InputError(where, "the shrunk " + std::string(Name(i)) + " covariance is not positive definite (Cholesky failed)");
    }
    gauss.lower = llt.matrixL();
    gauss.log_det = 2 * gauss.lower.diagonal().array().log().sum();
    gauss.whiten_t = gauss.lower.triangularView<Eigen::Lower>().solve(Eigen::MatrixXd::Identity(F, F)).transpose();
    for (CellGender g : kCellGenders) {
      const Moments m = ClassMoments(model, classes, options, g, i);
      Table t;
      t.mean = m.mean;
      t.has_class = m.has_class;
      t.u = gauss.lower.triangularView<Eigen::Lower>().solve(m.mean.transpose());
      t.w = gauss.lower.transpose().triangularView<Eigen::Upper>().solve(t.u);
      t.bias = -0.5 * t.u.colwise().squaredNorm();
      for (std::size_t c = 0; c < t.has_class.size(); ++c) {
        if (!t.has_class[c]) t.bias[static_cast<Eigen::Index>(c)] = kNegInf;
      }
      t.constant = t.bias.array() - 0.5 * gauss.log_det - 0.5 * static_cast<double>(F) * kLog2Pi;
      t.w_slots.assign(static_cast<std::size_t>(F * nb_kernel::kMaxClasses), 0.0);
      t.w_rows.assign(static_cast<std::size_t>(F * nb_kernel::kRowSlots), 0.0);
      for (Eigen::Index f = 0; f < F; ++f) {
        for (Eigen::Index c = 0; c < t.w.cols(); ++c) t.w_slots[static_cast<std::size_t>(f * nb_kernel::kMaxClasses + c)] = t.w(f, c);
        for (Eigen::Index c = 0; c < t.w.cols(); ++c) t.w_rows[static_cast<std::size_t>(f * nb_kernel::kRowSlots + c)] = t.w(f, c);
      }
      tables_.emplace(std::make_pair(g, i), std::move(t));
    }
    gaussians_.emplace(i, std::move(gauss));
  }
}

const SharedGaussians::Gaussian& SharedGaussians::GaussianFor(Intensity i) const {
  const auto it = gaussians_.find(i);
  if (it == gaussians_.end()) {
    throw std::invalid_argument("SharedGaussians: no covariance of intensity " + std::string(Name(i)) + " (there is one for mild and strong where the model has usable cells)");
  }
  return it->second;
}

const SharedGaussians::Table& SharedGaussians::TableFor(CellGender g, Intensity i) const {
  const auto it = tables_.find({g, i});
  if (it == tables_.end()) {
    throw std::invalid_argument("SharedGaussians: no table for " + std::string(Name(g)) + " " + std::string(Name(i)) +
                                " (tables exist for mild and strong where the model has usable cells)");
  }
  return it->second;
}

Eigen::VectorXd SharedGaussians::LogLikelihoods(CellGender g, Intensity i, const Eigen::VectorXd& x) const {
  const Gaussian& gauss = GaussianFor(i);
  const Table& t = TableFor(g, i);
  const Eigen::Index C = t.mean.rows(), F = x.size();
  if (F != t.mean.cols()) throw std::invalid_argument("SharedGaussians::LogLikelihoods: expected " + std::to_string(t.mean.cols()) + " FAP values, got " + std::to_string(F));
  Eigen::VectorXd ll(C);
  if (x.allFinite()) {
    const Eigen::VectorXd y = gauss.whiten_t.transpose() * x;
    for (Eigen::Index c = 0; c < C; ++c) ll[c] = -0.5 * (y - t.u.col(c)).squaredNorm() - 0.5 * gauss.log_det - 0.5 * static_cast<double>(F) * kLog2Pi;
  } else {
    // Exact marginal of the observed FAPs: their sub-vector and sub-matrix.
    std::vector<Eigen::Index> observed;
    for (Eigen::Index f = 0; f < F; ++f) {
      if (!std::isnan(x[f])) observed.push_back(f);
    }
    const auto O = static_cast<Eigen::Index>(observed.size());
    Eigen::MatrixXd sub(O, O);
    Eigen::VectorXd xo(O);
    for (Eigen::Index a = 0; a < O; ++a) {
      xo[a] = x[observed[static_cast<std::size_t>(a)]];
      for (Eigen::Index b = 0; b < O; ++b) sub(a, b) = gauss.sigma(observed[static_cast<std::size_t>(a)], observed[static_cast<std::size_t>(b)]);
    }
    const Eigen::LLT<Eigen::MatrixXd> llt(sub);
    const double log_det = O ? 2 * Eigen::MatrixXd(llt.matrixL()).diagonal().array().log().sum() : 0.0;
    for (Eigen::Index c = 0; c < C; ++c) {
      Eigen::VectorXd d(O);
      for (Eigen::Index a = 0; a < O; ++a) d[a] = xo[a] - t.mean(c, observed[static_cast<std::size_t>(a)]);
      const double quad = O ? llt.matrixL().solve(d).squaredNorm() : 0.0;
      ll[c] = -0.5 * quad - 0.5 * log_det - 0.5 * static_cast<double>(O) * kLog2Pi;
    }
  }
  for (Eigen::Index c = 0; c < C; ++c) {
    if (!t.has_class[static_cast<std::size_t>(c)]) ll[c] = kNegInf;
  }
  return ll;
}

void SharedGaussians::ScoreBlock(const SampleMatrix& X, Eigen::Index r0, Eigen::Index rows, CellGender g, Intensity i, bool common_dropped,
                                 const double* offset, double* out, Eigen::Index ld) const {
  using nb_kernel::kLanes;
  using nb_kernel::kMaxClasses;
  const Table& t = TableFor(g, i);
  const Eigen::Index C = num_classes_, F = X.cols();
  if (!common_dropped) {
    const Gaussian& gauss = GaussianFor(i);
    const Eigen::MatrixXd Y = X.middleRows(r0, rows) * gauss.whiten_t;
    const Eigen::VectorXd q = Y.rowwise().squaredNorm();
    Eigen::Map<Eigen::MatrixXd, 0, Eigen::OuterStride<>> ll(out, rows, C, Eigen::OuterStride<>(ld));
    ll.noalias() = Y * t.u;
    ll.colwise() -= 0.5 * q;
    ll.rowwise() += t.constant + Eigen::Map<const Eigen::RowVectorXd>(offset, C);
    return;
  }
  // The linear discriminants w_c x + b_c: the quadratic term and the normaliser are common to the classes.
  const bool row_major = X.outerStride() == 1 && X.innerStride() >= F && X.rows() > 1;
  std::array<double, kMaxClasses> start;
  for (Eigen::Index c = 0; c < kMaxClasses; ++c) start[static_cast<std::size_t>(c)] = c < C ? t.bias[c] + offset[c] : kNegInf;
  std::vector<double> pad;
  for (Eigen::Index n0 = 0; n0 < rows; n0 += kLanes) {
    const Eigen::Index lanes = std::min(kLanes, rows - n0);
    double acc[kMaxClasses][kLanes], bad[kLanes] = {};
    for (Eigen::Index c = 0; c < kMaxClasses; ++c) std::fill(acc[c], acc[c] + kLanes, start[static_cast<std::size_t>(c)]);
    if (row_major) {  // rows contiguous: read in place, no tile gathered
      nb_kernel::ScoreLinearRows(X.data() + (r0 + n0) * X.innerStride(), X.innerStride(), F, lanes, C, t.w_rows.data(), acc, bad);
    } else {
      Eigen::Index xld = 0;
      const double* x = nb_kernel::Lanes(X, r0 + n0, lanes, pad, xld);
      nb_kernel::ScoreLinearLanes(x, xld, F, C, t.w_slots.data(), acc, bad);
    }
    for (Eigen::Index n = 0; n < lanes; ++n) acc[0][n] += bad[n];  // a non-finite value: NaN, for the classifier's exact path
    for (Eigen::Index c = 0; c < C; ++c) std::copy(acc[c], acc[c] + lanes, out + c * ld + n0);
  }
}

}  // namespace fapbayes

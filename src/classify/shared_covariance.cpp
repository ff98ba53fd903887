#include "classify/shared_covariance.hpp"

#include <cmath>
#include <limits>

#include <Eigen/Cholesky>

#include "classify/nb_kernel.hpp"
#include "core/error.hpp"
#include "core/parallel.hpp"

namespace fapbayes {

namespace {
constexpr double kNegInf = -std::numeric_limits<double>::infinity();
const double kLog2Pi = std::log(2.0 * M_PI);
constexpr Eigen::Index kBlockRows = 1024;
// What LinearScores hands its emit: the class scores of a group of rows and their NaN flags.
using Scores = double[nb_kernel::kMaxClasses][nb_kernel::kLanes];
using Flags = double[nb_kernel::kLanes];
}  // namespace

SharedCovarianceBayes::SharedCovarianceBayes(const Model& model, ClassifierOptions options, const std::string& where)
    : Classifier(model, options, where) {
  if (!this->model().has_scatter()) {
    throw InputError(where, "the model has no scatter matrices (per-FAP statistics only): it supports the diagonal covariance, not the shared one");
  }
  const Eigen::Index F = this->model().num_faps();
  for (Intensity i : kCellIntensities) {
    if (!UsableIntensity(i)) continue;
    const PooledCovariance pooled = PoolCovariance(this->model(), i, this->options().variance, where);
    const ShrunkCovariance shrunk = ShrinkCovariance(pooled, ClassMoments(CellGender::kMixt, i).epsilon);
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
      const Moments m = ClassMoments(g, i);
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

const SharedCovarianceBayes::Gaussian& SharedCovarianceBayes::GaussianFor(Intensity i) const {
  const auto it = gaussians_.find(i);
  if (it == gaussians_.end()) IntensitiesFor(i);  // throws: the model has no cells at that intensity
  return it->second;
}

const SharedCovarianceBayes::Table& SharedCovarianceBayes::TableFor(CellGender g, Intensity i) const {
  const auto it = tables_.find({g, i});
  if (it == tables_.end()) IntensitiesFor(i);
  return it->second;
}

Eigen::VectorXd SharedCovarianceBayes::LogLikelihoods(CellGender g, Intensity i, const Eigen::VectorXd& x) const {
  const Gaussian& gauss = GaussianFor(i);
  const Table& t = TableFor(g, i);
  const Eigen::Index C = t.mean.rows(), F = x.size();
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

void SharedCovarianceBayes::ScoreBlock(const SampleMatrix& X, Eigen::Index r0, Eigen::Index rows, CellGender g, Intensity intensity,
                                       std::array<Eigen::MatrixXd, 2>& ll, std::array<bool, 2>& scored) const {
  scored = {false, false};
  const auto block = X.middleRows(r0, rows);
  for (Intensity i : IntensitiesFor(intensity)) {
    const Gaussian& gauss = GaussianFor(i);
    const Table& t = TableFor(g, i);
    const std::size_t k = IntensityIndex(i);
    Eigen::RowVectorXd constant = t.constant;
    if (intensity == Intensity::kUnknown) {
      for (Eigen::Index c = 0; c < constant.size(); ++c) constant[c] += log_intensity_weight(static_cast<std::size_t>(c), k);
    }
    const Eigen::MatrixXd Y = block * gauss.whiten_t;
    const Eigen::VectorXd q = Y.rowwise().squaredNorm();
    ll[k].noalias() = Y * t.u;
    ll[k].colwise() -= 0.5 * q;
    ll[k].rowwise() += constant;
    scored[k] = true;
  }
}

template <typename Emit>
void SharedCovarianceBayes::LinearScores(const SampleMatrix& X, const Table& t, Emit&& emit) const {
  using nb_kernel::kLanes;
  using nb_kernel::kMaxClasses;
  const auto C = static_cast<Eigen::Index>(classes().size()), F = X.cols();
  std::array<double, kMaxClasses> bias;
  bias.fill(kNegInf);
  for (Eigen::Index c = 0; c < C; ++c) bias[static_cast<std::size_t>(c)] = t.bias[c] + log_prior(classes()[static_cast<std::size_t>(c)]);
  // Blocks of rows on every core for large batches (the kernel is bound by memory bandwidth, which both cores share better than one).
  const Eigen::Index block = 16384;
  const auto blocks = static_cast<std::size_t>((X.rows() + block - 1) / block);
  const bool row_major = X.outerStride() == 1 && X.innerStride() >= F && X.rows() > 1;
  ParallelFor(blocks, X.rows() >= 2 * block ? 0 : 1, [&](std::size_t k) {
    const Eigen::Index r0 = static_cast<Eigen::Index>(k) * block, r1 = std::min(X.rows(), r0 + block);
    std::vector<double> pad;
    for (Eigen::Index n0 = r0; n0 < r1; n0 += kLanes) {
      const Eigen::Index lanes = std::min(kLanes, r1 - n0);
      double acc[kMaxClasses][kLanes], bad[kLanes] = {};
      for (Eigen::Index c = 0; c < kMaxClasses; ++c) std::fill(acc[c], acc[c] + kLanes, bias[static_cast<std::size_t>(c)]);
      if (row_major) {  // rows contiguous: read in place, no tile gathered
        nb_kernel::ScoreLinearRows(X.data() + n0 * X.innerStride(), X.innerStride(), F, lanes, C, t.w_rows.data(), acc, bad);
      } else {
        Eigen::Index ld = 0;
        const double* x = nb_kernel::Lanes(X, n0, lanes, pad, ld);
        nb_kernel::ScoreLinearLanes(x, ld, F, C, t.w_slots.data(), acc, bad);
      }
      emit(n0, lanes, acc, bad);
    }
  });
}

void SharedCovarianceBayes::ClassifyBatch(const SampleMatrix& X, Gender gender, Intensity given, std::vector<Prediction>& out) const {
  const Intensity intensity = AsGiven(given);
  CheckColumns(X.cols(), "SharedCovarianceBayes::ClassifyBatch");
  const CellGender g = ToCellGender(gender);
  const auto C = static_cast<Eigen::Index>(classes().size());
  out.resize(static_cast<std::size_t>(X.rows()));
  if (intensity != Intensity::kUnknown) {
    // One Gaussian per class, one covariance: the quadratic term is common to
    // the classes and cancels in the posteriors, which need only the linear
    // discriminants w_c x + b_c.
    IntensitiesFor(intensity);  // throws when the model lacks it
    LinearScores(X, TableFor(g, intensity), [&](Eigen::Index n0, Eigen::Index lanes, const Scores& acc, const Flags& bad) {
      for (Eigen::Index n = 0; n < lanes; ++n) {
        Prediction& p = out[static_cast<std::size_t>(n0 + n)];
        double top = acc[0][n];
        for (Eigen::Index c = 1; c < C; ++c) top = std::max(top, acc[c][n]);
        if (std::isnan(bad[n]) || !std::isfinite(top)) {  // unavailable values: the exact marginal
          p = Classify(X.row(n0 + n).transpose(), gender, intensity);
          continue;
        }
        p.intensity = PredictedIntensity(Normalise(&acc[0][n], nb_kernel::kLanes, p), intensity, 0, 0);
      }
    });
    return;
  }
  std::array<Eigen::MatrixXd, 2> ll;
  std::array<bool, 2> scored{};
  Eigen::MatrixXd jll;
  Eigen::RowVectorXd priors(C);
  for (Eigen::Index c = 0; c < C; ++c) priors[c] = log_prior(classes()[static_cast<std::size_t>(c)]);
  for (Eigen::Index r0 = 0; r0 < X.rows(); r0 += kBlockRows) {
    const Eigen::Index rows = std::min(kBlockRows, X.rows() - r0);
    ScoreBlock(X, r0, rows, g, intensity, ll, scored);
    if (scored[0] && scored[1]) {
      jll = ll[0].binaryExpr(ll[1], [](double a, double b) { return LogAddExp(a, b); });
    } else {
      jll = ll[scored[0] ? 0 : 1];
    }
    jll.rowwise() += priors;
    for (Eigen::Index n = 0; n < rows; ++n) {
      Prediction& p = out[static_cast<std::size_t>(r0 + n)];
      if (!std::isfinite(jll.row(n).maxCoeff()) || jll.row(n).hasNaN()) {  // unavailable values: the exact marginal
        p = Classify(X.row(r0 + n).transpose(), gender, intensity);
        continue;
      }
      const auto best = static_cast<Eigen::Index>(Normalise(&jll(n, 0), jll.outerStride(), p));
      p.intensity = PredictedIntensity(static_cast<std::size_t>(best), intensity, scored[0] ? ll[0](n, best) : kNegInf, scored[1] ? ll[1](n, best) : kNegInf);
    }
  }
}

std::vector<Emotion> SharedCovarianceBayes::PredictBatch(const SampleMatrix& X, Gender gender, Intensity given) const {
  const Intensity intensity = AsGiven(given);
  CheckColumns(X.cols(), "SharedCovarianceBayes::PredictBatch");
  std::vector<Emotion> out(static_cast<std::size_t>(X.rows()));
  if (intensity == Intensity::kUnknown) {  // a mixture of two Gaussians per class: not linear
    std::vector<Prediction> p;
    ClassifyBatch(X, gender, intensity, p);
    for (std::size_t k = 0; k < p.size(); ++k) out[k] = p[k].emotion;
    return out;
  }
  IntensitiesFor(intensity);  // throws when the model lacks it
  const auto C = static_cast<Eigen::Index>(classes().size());
  LinearScores(X, TableFor(ToCellGender(gender), intensity), [&](Eigen::Index n0, Eigen::Index lanes, const Scores& acc, const Flags& bad) {
    int best[nb_kernel::kLanes];
    double top[nb_kernel::kLanes];
    nb_kernel::BestLanes(acc, C, best, top);
    for (Eigen::Index n = 0; n < lanes; ++n) {
      const auto row = static_cast<std::size_t>(n0 + n);
      out[row] = std::isfinite(bad[n] + top[n]) ? classes()[static_cast<std::size_t>(best[n])] : Classify(X.row(n0 + n).transpose(), gender, intensity).emotion;
    }
  });
  return out;
}

}  // namespace fapbayes

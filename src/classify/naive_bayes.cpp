#include "classify/naive_bayes.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "classify/nb_kernel.hpp"

namespace fapbayes {

using nb_kernel::kLanes;
using nb_kernel::kMaxClasses;

namespace {
constexpr double kNegInf = -std::numeric_limits<double>::infinity();
const double kLog2Pi = std::log(2.0 * M_PI);
}  // namespace

DiagonalGaussians::DiagonalGaussians(const Model& model, const ClassifierOptions& options) : classes_(model.Emotions()) {
  if (static_cast<Eigen::Index>(classes_.size()) > kMaxClasses) throw std::invalid_argument("DiagonalGaussians: more classes than the kernel's slots");
  for (CellGender g : kCellGenders) {
    for (Intensity i : kCellIntensities) {
      if (UsableIntensity(model, i)) tables_.emplace(std::make_pair(g, i), BuildTable(model, options, g, i));
    }
  }
}

DiagonalGaussians::Table DiagonalGaussians::BuildTable(const Model& model, const ClassifierOptions& options, CellGender g, Intensity i) const {
  const Moments m = ClassMoments(model, classes_, options, g, i);
  const int C = static_cast<int>(classes_.size()), F = model.num_faps();
  Table t;
  t.has_class = m.has_class;
  t.used = m.used;
  t.mean = m.mean;
  t.inv_var = m.variance.cwiseInverse();
  t.log_norm = (-0.5 * (m.variance.array().log() + kLog2Pi)).matrix().cwiseProduct(t.used);
  t.log_norm_sum = t.log_norm.rowwise().sum();
  t.coef.assign(static_cast<std::size_t>(F) * 2 * kMaxClasses, 0.0);
  t.constant.fill(kNegInf);
  for (int c = 0; c < C; ++c) {
    if (!t.has_class[static_cast<std::size_t>(c)]) continue;
    double constant = t.log_norm_sum[c];
    for (int f = 0; f < F; ++f) {
      if (t.used(c, f) == 0.0) continue;
      const std::size_t at = static_cast<std::size_t>(f) * 2 * kMaxClasses + static_cast<std::size_t>(c);
      t.coef[at] = -0.5 * t.inv_var(c, f);
      t.coef[at + kMaxClasses] = t.mean(c, f) * t.inv_var(c, f);
      constant -= 0.5 * t.mean(c, f) * t.mean(c, f) * t.inv_var(c, f);
    }
    t.constant[static_cast<std::size_t>(c)] = constant;
  }
  return t;
}

const DiagonalGaussians::Table& DiagonalGaussians::TableFor(CellGender g, Intensity i) const {
  const auto it = tables_.find({g, i});
  if (it == tables_.end()) {
    throw std::invalid_argument("DiagonalGaussians: no table for " + std::string(Name(g)) + " " + std::string(Name(i)) +
                                " (tables exist for mild and strong where the model has usable cells)");
  }
  return it->second;
}

Eigen::VectorXd DiagonalGaussians::LogLikelihoods(CellGender g, Intensity i, const Eigen::VectorXd& x) const {
  const Table& t = TableFor(g, i);
  const Eigen::Index C = t.mean.rows();
  if (x.size() != t.mean.cols()) throw std::invalid_argument("DiagonalGaussians::LogLikelihoods: expected " + std::to_string(t.mean.cols()) + " FAP values, got " + std::to_string(x.size()));
  Eigen::VectorXd ll(C);
  if (x.allFinite()) {
    for (Eigen::Index c = 0; c < C; ++c) {
      ll[c] = t.log_norm_sum[c] - 0.5 * ((x.transpose() - t.mean.row(c)).array().square() * t.inv_var.row(c).array() *
                                         t.used.row(c).array()).sum();
    }
  } else {
    for (Eigen::Index c = 0; c < C; ++c) {
      double s = 0.0;
      for (Eigen::Index f = 0; f < x.size(); ++f) {
        if (std::isnan(x[f]) || t.used(c, f) == 0.0) continue;
        const double d = x[f] - t.mean(c, f);
        s += t.log_norm(c, f) - 0.5 * d * d * t.inv_var(c, f);
      }
      ll[c] = s;
    }
  }
  for (Eigen::Index c = 0; c < C; ++c) {
    if (!t.has_class[static_cast<std::size_t>(c)]) ll[c] = kNegInf;
  }
  return ll;
}

void DiagonalGaussians::ScoreBlock(const SampleMatrix& X, Eigen::Index r0, Eigen::Index rows, CellGender g, Intensity i, bool /*common_dropped*/,
                                   const double* offset, double* out, Eigen::Index ld) const {
  const Table& t = TableFor(g, i);
  const auto C = static_cast<Eigen::Index>(classes_.size());
  std::array<double, kMaxClasses> start;
  for (Eigen::Index c = 0; c < kMaxClasses; ++c) start[static_cast<std::size_t>(c)] = c < C ? t.constant[static_cast<std::size_t>(c)] + offset[c] : kNegInf;
  std::vector<double> pad;
  for (Eigen::Index n0 = 0; n0 < rows; n0 += kLanes) {
    const Eigen::Index lanes = std::min(kLanes, rows - n0);
    Eigen::Index xld = 0;
    const double* x = nb_kernel::Lanes(X, r0 + n0, lanes, pad, xld);
    double acc[kMaxClasses][kLanes], bad[kLanes] = {};
    for (Eigen::Index c = 0; c < kMaxClasses; ++c) std::fill(acc[c], acc[c] + kLanes, start[static_cast<std::size_t>(c)]);
    nb_kernel::ScoreLanes(x, xld, X.cols(), t.coef.data(), acc, bad);
    for (Eigen::Index n = 0; n < lanes; ++n) acc[0][n] += bad[n];  // a non-finite value: NaN, for the classifier's exact path
    for (Eigen::Index c = 0; c < C; ++c) std::copy(acc[c], acc[c] + lanes, out + c * ld + n0);
  }
}

DiagonalGaussians::Gaussians DiagonalGaussians::ClassGaussians(Emotion e, Gender gender, Intensity intensity) const {
  const Table& t = TableFor(ToCellGender(gender), intensity);
  for (std::size_t c = 0; c < classes_.size(); ++c) {
    if (classes_[c] == e) return {t.mean.row(static_cast<Eigen::Index>(c)).transpose(), t.inv_var.row(static_cast<Eigen::Index>(c)).cwiseInverse().transpose()};
  }
  throw std::invalid_argument("DiagonalGaussians::ClassGaussians: the model has no class " + std::string(Name(e)));
}

}  // namespace fapbayes

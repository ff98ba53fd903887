#include "classify/regularized.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <Eigen/Cholesky>

#include "core/error.hpp"
#include "core/text.hpp"

namespace fapbayes {

namespace {

constexpr double kLog2Pi = 1.8378770664093454835606594728112;

Gender GenderOf(CellGender g) { return g == CellGender::kFemale ? Gender::kFemale : g == CellGender::kMale ? Gender::kMale : Gender::kUnknown; }

// The scatter matrix and sample count of class e's cell at gender g (else mixt) serving intensity i; nullptr without a usable one.
const Eigen::MatrixXd* ClassScatter(const Model& model, Emotion e, CellGender g, Intensity i, double& n) {
  for (CellGender cg : {g, CellGender::kMixt}) {
    for (Intensity ci : {i, Intensity::kNone}) {
      const CellKey key{e, cg, ci};
      const Model::Cell* cell = model.FindCell(key);
      if (!cell) continue;
      const Eigen::MatrixXd* s = model.FindScatter(key);
      n = 0;
      for (const auto& stats : *cell) {
        if (stats) n = std::max(n, stats->n);
      }
      if (s && n >= 2) return s;
    }
  }
  return nullptr;
}

}  // namespace

RegularizedGaussians::RegularizedGaussians(const Model& model, const ClassifierOptions& options, const std::string& where) : alpha_(options.rda_alpha) {
  if (!(alpha_ > 0 && alpha_ <= 1)) throw std::invalid_argument("RegularizedGaussians: the blend alpha must be in (0, 1], found " + FormatNumber(alpha_));
  const SharedGaussians shared(model, options, where);
  const std::vector<Emotion> classes = model.Emotions();
  const auto F = static_cast<Eigen::Index>(model.num_faps());
  for (Intensity i : {Intensity::kMild, Intensity::kStrong}) {
    if (!UsableIntensity(model, i)) continue;
    const Eigen::MatrixXd& pooled = shared.SharedCovarianceOf(i);
    for (CellGender g : kCellGenders) {
      const Eigen::MatrixXd& means = shared.ClassMeans(GenderOf(g), i);
      std::vector<Class>& table = tables_[{g, i}];
      table.resize(classes.size());
      for (std::size_t c = 0; c < classes.size(); ++c) {
        Class& k = table[c];
        k.has = ClassCell(model, classes[c], g, i) || ClassCell(model, classes[c], CellGender::kMixt, i);
        if (!k.has) continue;
        k.mean = means.row(static_cast<Eigen::Index>(c)).transpose();
        double n = 0;
        const Eigen::MatrixXd* scatter = ClassScatter(model, classes[c], g, i, n);
        k.sigma = scatter && scatter->rows() == F ? ((1 - alpha_) / (n - 1)) * *scatter + alpha_ * pooled : pooled;
        const Eigen::LLT<Eigen::MatrixXd> llt(k.sigma);
        if (llt.info() != Eigen::Success) throw InputError(where, "the regularised covariance of " + std::string(Name(classes[c])) + " is not positive definite");
        k.lower = llt.matrixL();
        k.constant = -k.lower.diagonal().array().log().sum() - 0.5 * static_cast<double>(F) * kLog2Pi;
      }
    }
  }
}

std::string RegularizedGaussians::Description() const {
  return "Gaussian Bayes, a covariance per class shrunk toward the shared one (RDA, alpha " + FormatNumber(alpha_) + ")";
}

const std::vector<RegularizedGaussians::Class>& RegularizedGaussians::TableFor(CellGender g, Intensity i) const {
  const auto it = tables_.find({g, i});
  if (it == tables_.end()) throw std::invalid_argument("RegularizedGaussians: no tables for intensity " + std::string(Name(i)));
  return it->second;
}

Eigen::VectorXd RegularizedGaussians::LogLikelihoods(CellGender g, Intensity i, const Eigen::VectorXd& x) const {
  const std::vector<Class>& table = TableFor(g, i);
  Eigen::VectorXd out(static_cast<Eigen::Index>(table.size()));
  std::vector<Eigen::Index> seen;
  for (Eigen::Index f = 0; f < x.size(); ++f) {
    if (!std::isnan(x[f])) seen.push_back(f);
  }
  const auto P = static_cast<Eigen::Index>(seen.size());
  for (std::size_t c = 0; c < table.size(); ++c) {
    const Class& k = table[c];
    if (!k.has) {
      out[static_cast<Eigen::Index>(c)] = -std::numeric_limits<double>::infinity();
      continue;
    }
    if (P == x.size()) {  // every FAP: the stored factor
      const Eigen::VectorXd z = k.lower.triangularView<Eigen::Lower>().solve(x - k.mean);
      out[static_cast<Eigen::Index>(c)] = k.constant - 0.5 * z.squaredNorm();
      continue;
    }
    // The marginal of the observed FAPs: their sub-vector and sub-matrix.
    Eigen::VectorXd d(P);
    Eigen::MatrixXd s(P, P);
    for (Eigen::Index a = 0; a < P; ++a) {
      d[a] = x[seen[static_cast<std::size_t>(a)]] - k.mean[seen[static_cast<std::size_t>(a)]];
      for (Eigen::Index b = 0; b < P; ++b) s(a, b) = k.sigma(seen[static_cast<std::size_t>(a)], seen[static_cast<std::size_t>(b)]);
    }
    const Eigen::LLT<Eigen::MatrixXd> llt(s);
    const Eigen::MatrixXd lower = llt.matrixL();
    const Eigen::VectorXd z = lower.triangularView<Eigen::Lower>().solve(d);
    out[static_cast<Eigen::Index>(c)] = -lower.diagonal().array().log().sum() - 0.5 * static_cast<double>(P) * kLog2Pi - 0.5 * z.squaredNorm();
  }
  return out;
}

void RegularizedGaussians::ScoreBlock(const SampleMatrix& X, Eigen::Index r0, Eigen::Index rows, CellGender g, Intensity i, bool /*common_dropped*/,
                                      const double* offset, double* out, Eigen::Index ld) const {
  // Full log-likelihoods (nothing is common to the classes: each has its own covariance).
  const std::vector<Class>& table = TableFor(g, i);
  const Eigen::MatrixXd block_t = X.middleRows(r0, rows).transpose();  // F x rows; a NaN makes its row's scores NaN
  for (std::size_t c = 0; c < table.size(); ++c) {
    const Class& k = table[c];
    double* o = out + static_cast<Eigen::Index>(c) * ld;
    if (!k.has) {
      for (Eigen::Index n = 0; n < rows; ++n) o[n] = -std::numeric_limits<double>::infinity();
      continue;
    }
    const Eigen::MatrixXd z = k.lower.triangularView<Eigen::Lower>().solve(block_t.colwise() - k.mean);
    const Eigen::RowVectorXd q = z.colwise().squaredNorm();
    for (Eigen::Index n = 0; n < rows; ++n) o[n] = k.constant - 0.5 * q[n] + offset[c];
  }
}

}  // namespace fapbayes

#include "classify/naive_bayes.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/error.hpp"

namespace fapbayes {

namespace {
constexpr double kNegInf = -std::numeric_limits<double>::infinity();
constexpr double kMinVarianceFloor = 1e-12;  // FAPU^2
const double kLog2Pi = std::log(2.0 * M_PI);

int IntensityIndex(Intensity i) { return i == Intensity::kMild ? 0 : 1; }

bool Usable(const std::optional<FapStats>& s) { return s && (s->n >= 2 || s->n == 0); }
}  // namespace

double LogSumExp(const Eigen::VectorXd& v) {
  if (v.size() == 0) return kNegInf;
  const double m = v.maxCoeff();
  if (!std::isfinite(m)) return m;
  return m + std::log((v.array() - m).exp().sum());
}

GaussianNaiveBayes::GaussianNaiveBayes(const Model& model, ClassifierOptions options, const std::string& where)
    : model_(model), options_(options), where_(where), classes_(model.Emotions()) {
  if (classes_.empty()) throw InputError(where_, "the model has no cells: nothing to classify with");
  log_prior_.fill(kNegInf);
  if (options_.trained_priors) {
    if (!model_.has_counts()) throw InputError(where_, "--priors trained: the model records no training counts (use uniform priors)");
    std::array<double, kNumEmotions> n{};
    double total = 0;
    for (const auto& [key, count] : model_.counts()) {
      n[static_cast<std::size_t>(key.first)] += count;
      total += count;
    }
    for (Emotion e : classes_) log_prior_[static_cast<std::size_t>(e)] = std::log(n[static_cast<std::size_t>(e)] / total);
  } else {
    for (Emotion e : classes_) log_prior_[static_cast<std::size_t>(e)] = -std::log(static_cast<double>(classes_.size()));
  }
  log_intensity_weight_.resize(classes_.size());
  for (std::size_t c = 0; c < classes_.size(); ++c) {
    std::array<double, 2> w{};
    for (Intensity i : kCellIntensities) {
      bool has = false;
      for (CellGender g : kCellGenders) has = has || model_.FindCell({classes_[c], g, i}) != nullptr;
      w[static_cast<std::size_t>(IntensityIndex(i))] = has ? 1.0 : 0.0;
    }
    if (model_.has_counts()) {
      for (Intensity i : kCellIntensities) {
        const auto it = model_.counts().find({classes_[c], i});
        const std::size_t k = static_cast<std::size_t>(IntensityIndex(i));
        w[k] = w[k] > 0 && it != model_.counts().end() ? it->second : 0.0;
      }
    }
    const double sum = w[0] + w[1];
    for (std::size_t k = 0; k < 2; ++k) log_intensity_weight_[c][k] = sum > 0 && w[k] > 0 ? std::log(w[k] / sum) : kNegInf;
  }
  for (CellGender g : kCellGenders) {
    for (Intensity i : kCellIntensities) {
      if (model_.HasIntensity(i)) tables_.emplace(std::make_pair(g, i), BuildTable(g, i));
    }
  }
}

GaussianNaiveBayes::Table GaussianNaiveBayes::BuildTable(CellGender g, Intensity i) const {
  const int C = static_cast<int>(classes_.size()), F = model_.num_faps();
  Eigen::MatrixXd mean = Eigen::MatrixXd::Zero(C, F), var = Eigen::MatrixXd::Ones(C, F);
  Eigen::MatrixXi present = Eigen::MatrixXi::Zero(C, F);
  Table t;
  t.has_class.assign(static_cast<std::size_t>(C), false);
  std::vector<FapStats> pooled(static_cast<std::size_t>(F));
  for (int c = 0; c < C; ++c) {
    const Model::Cell* own = g == CellGender::kMixt ? nullptr : model_.FindCell({classes_[static_cast<std::size_t>(c)], g, i});
    const Model::Cell* mixt = model_.FindCell({classes_[static_cast<std::size_t>(c)], CellGender::kMixt, i});
    t.has_class[static_cast<std::size_t>(c)] = own || mixt;
    for (int f = 0; f < F; ++f) {
      const std::optional<FapStats>* s = nullptr;
      if (own && Usable((*own)[static_cast<std::size_t>(f)])) s = &(*own)[static_cast<std::size_t>(f)];
      if (!s && mixt && Usable((*mixt)[static_cast<std::size_t>(f)])) s = &(*mixt)[static_cast<std::size_t>(f)];
      if (!s) continue;
      const FapStats& st = **s;
      present(c, f) = 1;
      mean(c, f) = st.mean;
      var(c, f) = options_.variance == VarianceEstimate::kMaximumLikelihood ? st.MlVariance() : st.SampleVariance();
      // Pooled data of the cells in use, for the variance floor. Statistics
      // without counts weigh as one sample with their own spread.
      FapStats as_data = st.has_counts() ? st : FapStats{1.0, st.mean, 0.0, 0.0};
      FapStats& p = pooled[static_cast<std::size_t>(f)];
      p = Merge(p, as_data);
      if (!st.has_counts()) p.m2 += st.sd * st.sd;
    }
  }
  double max_var = 0.0;
  for (const FapStats& p : pooled) {
    if (p.n > 0) max_var = std::max(max_var, p.m2 / p.n);
  }
  const double epsilon = std::max(options_.var_smoothing * max_var, kMinVarianceFloor);
  t.used = Eigen::MatrixXd::Zero(C, F);
  for (int f = 0; f < F; ++f) {
    int have = 0;
    double mu = 0.0, second = 0.0;
    for (int c = 0; c < C; ++c) {
      if (!present(c, f)) continue;
      ++have;
      mu += mean(c, f);
      second += var(c, f) + mean(c, f) * mean(c, f);
    }
    if (have == 0) continue;  // no class has this FAP: ignored
    mu /= have;
    const double background_var = std::max(second / have - mu * mu, 0.0);
    for (int c = 0; c < C; ++c) {
      if (!t.has_class[static_cast<std::size_t>(c)]) continue;
      t.used(c, f) = 1.0;
      if (!present(c, f)) {
        mean(c, f) = mu;
        var(c, f) = background_var;
      }
    }
  }
  var.array() += epsilon;
  t.mean = mean;
  t.inv_var = var.cwiseInverse();
  t.log_norm = (-0.5 * (var.array().log() + kLog2Pi)).matrix().cwiseProduct(t.used);
  t.log_norm_sum = t.log_norm.rowwise().sum();
  return t;
}

const GaussianNaiveBayes::Table& GaussianNaiveBayes::TableFor(CellGender g, Intensity i) const {
  const auto it = tables_.find({g, i});
  if (it == tables_.end()) throw InputError(where_, "the model has no " + std::string(Name(i)) + " cells (it has " +
                                                        (model_.HasIntensity(Intensity::kMild) ? "mild" : "strong") + " ones)");
  return it->second;
}

Eigen::VectorXd GaussianNaiveBayes::LogLikelihoods(const Table& t, const Eigen::VectorXd& x) const {
  const Eigen::Index C = t.mean.rows();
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

Prediction GaussianNaiveBayes::Classify(const Eigen::VectorXd& x, Gender gender, Intensity intensity) const {
  if (x.size() != model_.num_faps()) {
    throw std::invalid_argument("GaussianNaiveBayes::Classify: expected " + std::to_string(model_.num_faps()) + " FAP values, got " +
                                std::to_string(x.size()));
  }
  const CellGender g = ToCellGender(gender);
  const std::size_t C = classes_.size();
  Eigen::VectorXd jll(static_cast<Eigen::Index>(C));
  // Per class, the log-likelihood at each intensity (for the predicted intensity).
  std::vector<std::array<double, 2>> by_intensity(C, {kNegInf, kNegInf});
  if (intensity != Intensity::kUnknown) {
    jll = LogLikelihoods(TableFor(g, intensity), x);
    for (std::size_t c = 0; c < C; ++c) by_intensity[c][static_cast<std::size_t>(IntensityIndex(intensity))] = jll[static_cast<Eigen::Index>(c)];
  } else {
    jll.setConstant(kNegInf);
    for (Intensity i : kCellIntensities) {
      if (!model_.HasIntensity(i)) continue;
      const Eigen::VectorXd ll = LogLikelihoods(TableFor(g, i), x);
      for (std::size_t c = 0; c < C; ++c) {
        const double term = log_intensity_weight_[c][static_cast<std::size_t>(IntensityIndex(i))] + ll[static_cast<Eigen::Index>(c)];
        by_intensity[c][static_cast<std::size_t>(IntensityIndex(i))] = term;
        const double a = jll[static_cast<Eigen::Index>(c)];
        const double m = std::max(a, term);
        jll[static_cast<Eigen::Index>(c)] = std::isfinite(m) ? m + std::log(std::exp(a - m) + std::exp(term - m)) : m;
      }
    }
  }
  for (std::size_t c = 0; c < C; ++c) jll[static_cast<Eigen::Index>(c)] += log_prior_[static_cast<std::size_t>(classes_[c])];
  const double norm = LogSumExp(jll);
  Prediction p;
  p.log_posterior.fill(kNegInf);
  p.posterior.fill(0.0);
  Eigen::Index best = 0;
  jll.maxCoeff(&best);
  if (!std::isfinite(norm)) throw InputError(where_, "no class of the model can score this sample");
  for (std::size_t c = 0; c < C; ++c) {
    const auto e = static_cast<std::size_t>(classes_[c]);
    p.log_posterior[e] = jll[static_cast<Eigen::Index>(c)] - norm;
    p.posterior[e] = std::exp(p.log_posterior[e]);
  }
  p.emotion = classes_[static_cast<std::size_t>(best)];
  const auto& bi = by_intensity[static_cast<std::size_t>(best)];
  p.intensity = intensity != Intensity::kUnknown ? intensity : (bi[0] > bi[1] ? Intensity::kMild : Intensity::kStrong);
  return p;
}

GaussianNaiveBayes::Gaussians GaussianNaiveBayes::ClassGaussians(Emotion e, Gender gender, Intensity intensity) const {
  const Table& t = TableFor(ToCellGender(gender), intensity);
  for (std::size_t c = 0; c < classes_.size(); ++c) {
    if (classes_[c] == e) return {t.mean.row(static_cast<Eigen::Index>(c)).transpose(), t.inv_var.row(static_cast<Eigen::Index>(c)).cwiseInverse().transpose()};
  }
  throw InputError(where_, "the model has no cells of " + std::string(Name(e)));
}

}  // namespace fapbayes

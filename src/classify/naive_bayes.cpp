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
  t.quad = -0.5 * t.inv_var.cwiseProduct(t.used);
  t.lin = t.mean.cwiseProduct(t.inv_var).cwiseProduct(t.used);
  t.constant = (t.log_norm_sum - 0.5 * t.mean.cwiseProduct(t.mean).cwiseProduct(t.inv_var).cwiseProduct(t.used).rowwise().sum()).transpose();
  for (int c = 0; c < C; ++c) {
    if (!t.has_class[static_cast<std::size_t>(c)]) t.constant[c] = kNegInf;
  }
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

Eigen::MatrixXd GaussianNaiveBayes::JointLogLikelihoods(const Eigen::MatrixXd& X, Gender gender, Intensity intensity,
                                                         std::array<Eigen::MatrixXd, 2>* by_intensity) const {
  if (X.cols() != model_.num_faps()) {
    throw std::invalid_argument("GaussianNaiveBayes: expected " + std::to_string(model_.num_faps()) + " FAP columns, got " + std::to_string(X.cols()));
  }
  const Eigen::Index C = static_cast<Eigen::Index>(classes_.size());
  const CellGender g = ToCellGender(gender);
  const Eigen::MatrixXd X2 = X.cwiseProduct(X);
  Eigen::RowVectorXd log_prior(C);
  for (Eigen::Index c = 0; c < C; ++c) log_prior[c] = log_prior_[static_cast<std::size_t>(classes_[static_cast<std::size_t>(c)])];
  // Per intensity the joint log-likelihood with the class's intensity weight; combined by log-sum-exp.
  Eigen::MatrixXd jll;
  bool first = true;
  for (Intensity i : kCellIntensities) {
    if (intensity != Intensity::kUnknown ? i != intensity : !model_.HasIntensity(i)) continue;
    const Table& t = TableFor(g, i);
    Eigen::MatrixXd ll = X2 * t.quad.transpose() + X * t.lin.transpose();
    ll.rowwise() += t.constant;
    if (intensity == Intensity::kUnknown) {
      for (Eigen::Index c = 0; c < C; ++c) ll.col(c).array() += log_intensity_weight_[static_cast<std::size_t>(c)][static_cast<std::size_t>(IntensityIndex(i))];
    }
    if (first) {
      jll = ll;
      first = false;
    } else {
      const Eigen::ArrayXXd m = jll.array().max(ll.array());
      const Eigen::ArrayXXd safe = m.isFinite().select(m, 0.0);
      jll = (safe + ((jll.array() - safe).exp() + (ll.array() - safe).exp()).log()).matrix();
      jll = m.isFinite().select(jll.array(), m).matrix();
    }
    if (by_intensity) (*by_intensity)[static_cast<std::size_t>(IntensityIndex(i))] = std::move(ll);
  }
  if (first) TableFor(g, intensity);  // throws: the model has no cells at that intensity
  jll.rowwise() += log_prior;
  return jll;
}

namespace {
// Batches are processed in blocks of rows that stay in the cache.
constexpr Eigen::Index kBlockRows = 4096;
}  // namespace

std::vector<Emotion> GaussianNaiveBayes::PredictBatch(const Eigen::MatrixXd& X, Gender gender, Intensity intensity) const {
  if (X.rows() > kBlockRows) {
    std::vector<Emotion> out;
    out.reserve(static_cast<std::size_t>(X.rows()));
    for (Eigen::Index r0 = 0; r0 < X.rows(); r0 += kBlockRows) {
      const auto part = PredictBatch(X.middleRows(r0, std::min(kBlockRows, X.rows() - r0)), gender, intensity);
      out.insert(out.end(), part.begin(), part.end());
    }
    return out;
  }
  const Eigen::MatrixXd jll = JointLogLikelihoods(X, gender, intensity, nullptr);
  const Eigen::Array<bool, Eigen::Dynamic, 1> finite = X.array().isFinite().rowwise().all();
  std::vector<Emotion> out(static_cast<std::size_t>(X.rows()));
  for (Eigen::Index n = 0; n < X.rows(); ++n) {
    if (!finite[n]) {
      out[static_cast<std::size_t>(n)] = Classify(X.row(n).transpose(), gender, intensity).emotion;
      continue;
    }
    Eigen::Index best = 0;
    jll.row(n).maxCoeff(&best);
    out[static_cast<std::size_t>(n)] = classes_[static_cast<std::size_t>(best)];
  }
  return out;
}

void GaussianNaiveBayes::ClassifyBatch(const Eigen::MatrixXd& X, Gender gender, Intensity intensity, std::vector<Prediction>& out) const {
  if (X.rows() > kBlockRows) {
    out.resize(static_cast<std::size_t>(X.rows()));
    std::vector<Prediction> part;
    for (Eigen::Index r0 = 0; r0 < X.rows(); r0 += kBlockRows) {
      ClassifyBatch(X.middleRows(r0, std::min(kBlockRows, X.rows() - r0)), gender, intensity, part);
      std::copy(part.begin(), part.end(), out.begin() + r0);
    }
    return;
  }
  const Eigen::Index N = X.rows(), C = static_cast<Eigen::Index>(classes_.size());
  out.resize(static_cast<std::size_t>(N));
  if (N == 0) return;
  std::array<Eigen::MatrixXd, 2> by_intensity;
  const Eigen::MatrixXd jll = JointLogLikelihoods(X, gender, intensity, &by_intensity);
  const Eigen::VectorXd row_max = jll.rowwise().maxCoeff();
  const Eigen::VectorXd norm = row_max.array() + (jll.colwise() - row_max).array().exp().rowwise().sum().log();
  const Eigen::MatrixXd log_post = jll.colwise() - norm;
  const Eigen::MatrixXd post = log_post.array().exp().matrix();
  const Eigen::Array<bool, Eigen::Dynamic, 1> finite = X.array().isFinite().rowwise().all();
  for (Eigen::Index n = 0; n < N; ++n) {
    if (!finite[n]) {
      out[static_cast<std::size_t>(n)] = Classify(X.row(n).transpose(), gender, intensity);
      continue;
    }
    if (!std::isfinite(norm[n])) throw InputError(where_, "no class of the model can score this sample");
    Prediction& p = out[static_cast<std::size_t>(n)];
    p.log_posterior.fill(kNegInf);
    p.posterior.fill(0.0);
    Eigen::Index best = 0;
    jll.row(n).maxCoeff(&best);
    for (Eigen::Index c = 0; c < C; ++c) {
      const auto e = static_cast<std::size_t>(classes_[static_cast<std::size_t>(c)]);
      p.log_posterior[e] = log_post(n, c);
      p.posterior[e] = post(n, c);
    }
    p.emotion = classes_[static_cast<std::size_t>(best)];
    if (intensity != Intensity::kUnknown) {
      p.intensity = intensity;
    } else {
      const double mild = by_intensity[0].size() ? by_intensity[0](n, best) : kNegInf;
      const double strong = by_intensity[1].size() ? by_intensity[1](n, best) : kNegInf;
      p.intensity = mild > strong ? Intensity::kMild : Intensity::kStrong;
    }
  }
}

void ClassifyMany(const GaussianNaiveBayes& nb, const std::vector<const Eigen::VectorXd*>& x, const std::vector<Gender>& genders,
                  const std::vector<Intensity>& intensities, std::vector<Prediction>& out, std::vector<std::string>& failed) {
  out.assign(x.size(), Prediction{});
  failed.assign(x.size(), std::string());
  std::map<std::pair<Gender, Intensity>, std::vector<std::size_t>> groups;
  for (std::size_t k = 0; k < x.size(); ++k) groups[{genders[k], intensities[k]}].push_back(k);
  const Eigen::Index F = nb.model().num_faps();
  std::vector<Prediction> batch;
  for (const auto& [labels, members] : groups) {
    Eigen::MatrixXd X(static_cast<Eigen::Index>(members.size()), F);
    for (std::size_t r = 0; r < members.size(); ++r) X.row(static_cast<Eigen::Index>(r)) = x[members[r]]->transpose();
    try {
      nb.ClassifyBatch(X, labels.first, labels.second, batch);
    } catch (const InputError& e) {
      for (std::size_t k : members) failed[k] = e.what();
      continue;
    }
    for (std::size_t r = 0; r < members.size(); ++r) out[members[r]] = batch[r];
  }
}

GaussianNaiveBayes::Gaussians GaussianNaiveBayes::ClassGaussians(Emotion e, Gender gender, Intensity intensity) const {
  const Table& t = TableFor(ToCellGender(gender), intensity);
  for (std::size_t c = 0; c < classes_.size(); ++c) {
    if (classes_[c] == e) return {t.mean.row(static_cast<Eigen::Index>(c)).transpose(), t.inv_var.row(static_cast<Eigen::Index>(c)).cwiseInverse().transpose()};
  }
  throw InputError(where_, "the model has no cells of " + std::string(Name(e)));
}

}  // namespace fapbayes

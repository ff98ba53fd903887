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

// Batch scoring: class slots of the kernel (a model has at most six classes).
constexpr Eigen::Index kMaxClasses = kNumEmotions;
// Rows scored together: eight doubles, two AVX registers, per class slot.
constexpr Eigen::Index kLanes = 8;
// Rows per tile: the tile's share of X (rows x FAPs doubles) stays near 128 KiB.
Eigen::Index TileRows(Eigen::Index faps) { return std::max<Eigen::Index>(kLanes, 16384 / std::max<Eigen::Index>(faps, 1) / kLanes * kLanes); }

inline double MulAdd(double a, double b, double c) {
#ifdef __FMA__
  return std::fma(a, b, c);  // one instruction where the CPU has FMA
#else
  return a * b + c;  // std::fma would be a slow library call
#endif
}

// acc[c][n] += sum_f x_nf * (lin_cf + x_nf * quad_cf) for kLanes rows of a
// column-major block x (leading dimension ld, F columns); bad[n] turns NaN
// when a value of row n is NaN or infinite (x * 0 is NaN exactly then).
void ScoreLanes(const double* x, Eigen::Index ld, Eigen::Index F, const double* coef, double (&acc)[kMaxClasses][kLanes], double (&bad)[kLanes]) {
  for (Eigen::Index f = 0; f < F; ++f, x += ld, coef += 2 * kMaxClasses) {
    __builtin_prefetch(x + 8 * kLanes);  // the same column 8 lane groups on: memory-bound batches ran 1.5x faster with it
    double xv[kLanes];
    for (Eigen::Index n = 0; n < kLanes; ++n) xv[n] = x[n];
    for (Eigen::Index n = 0; n < kLanes; ++n) bad[n] += xv[n] * 0.0;
    for (Eigen::Index c = 0; c < kMaxClasses; ++c) {
      const double q = coef[c], l = coef[kMaxClasses + c];
      for (Eigen::Index n = 0; n < kLanes; ++n) acc[c][n] = MulAdd(xv[n], MulAdd(xv[n], q, l), acc[c][n]);
    }
  }
}

void CheckColumns(const Eigen::MatrixXd& X, int faps) {
  if (X.cols() != faps) throw std::invalid_argument("GaussianNaiveBayes: expected " + std::to_string(faps) + " FAP columns, got " + std::to_string(X.cols()));
}

double LogAddExp(double a, double b) {
  const double m = std::max(a, b);
  return std::isfinite(m) ? m + std::log(std::exp(a - m) + std::exp(b - m)) : m;
}
}  // namespace

// Scores of one tile of rows: per class slot c and row n, at [c * capacity + n].
struct GaussianNaiveBayes::Tile {
  explicit Tile(Eigen::Index faps) : capacity(TileRows(faps)), pad(static_cast<std::size_t>(faps * kLanes)) {
    jll.resize(static_cast<std::size_t>(kMaxClasses * capacity));
    for (auto& b : by_intensity) b.resize(jll.size());
    bad.resize(static_cast<std::size_t>(capacity));
  }
  double& at(std::vector<double>& v, Eigen::Index c, Eigen::Index n) const { return v[static_cast<std::size_t>(c * capacity + n)]; }
  // The class (of the first C slots) with the highest joint log-likelihood in row n, and that value.
  Eigen::Index Best(Eigen::Index C, Eigen::Index n, double& top) {
    Eigen::Index best = 0;
    top = at(jll, 0, n);
    for (Eigen::Index c = 1; c < C; ++c) {
      const double v = at(jll, c, n);
      if (v > top) top = v, best = c;
    }
    return best;
  }
  // Row n needs Classify: a value was NaN or infinite, or the scores are NaN.
  bool Unscorable(Eigen::Index n, double top) const { return std::isnan(bad[static_cast<std::size_t>(n)] + top); }
  Eigen::Index capacity, rows = 0;
  std::vector<double> jll;                         // with the priors
  std::array<std::vector<double>, 2> by_intensity; // (mild, strong), weighted, without the priors
  std::array<bool, 2> scored{};                    // which intensities by_intensity holds
  std::vector<double> bad;                         // NaN for rows with a non-finite value
  std::vector<double> pad;                         // the last rows, copied and padded to kLanes
};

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

void GaussianNaiveBayes::ScoreTile(const Eigen::MatrixXd& X, Eigen::Index r0, Gender gender, Intensity intensity, Tile& tile) const {
  const Eigen::Index C = static_cast<Eigen::Index>(classes_.size()), F = X.cols();
  const CellGender g = ToCellGender(gender);
  tile.rows = std::min(tile.capacity, X.rows() - r0);
  tile.scored = {false, false};
  bool first = true;
  for (Intensity i : kCellIntensities) {
    if (intensity != Intensity::kUnknown ? i != intensity : !model_.HasIntensity(i)) continue;
    const Table& t = TableFor(g, i);
    const auto k = static_cast<std::size_t>(IntensityIndex(i));
    std::vector<double>& ll = tile.by_intensity[k];
    tile.scored[k] = true;
    std::array<double, kMaxClasses> start = t.constant;
    if (intensity == Intensity::kUnknown) {
      for (Eigen::Index c = 0; c < C; ++c) start[static_cast<std::size_t>(c)] += log_intensity_weight_[static_cast<std::size_t>(c)][k];
    }
    for (Eigen::Index n0 = 0; n0 < tile.rows; n0 += kLanes) {
      const Eigen::Index lanes = std::min(kLanes, tile.rows - n0);
      const double* x = X.data() + r0 + n0;
      Eigen::Index ld = X.outerStride();
      if (lanes < kLanes) {  // the last rows, padded with zeros
        std::fill(tile.pad.begin(), tile.pad.end(), 0.0);
        for (Eigen::Index f = 0; f < F; ++f) std::copy(x + f * ld, x + f * ld + lanes, tile.pad.begin() + f * kLanes);
        x = tile.pad.data();
        ld = kLanes;
      }
      double acc[kMaxClasses][kLanes], bad[kLanes] = {};
      for (Eigen::Index c = 0; c < kMaxClasses; ++c) std::fill(acc[c], acc[c] + kLanes, start[static_cast<std::size_t>(c)]);
      ScoreLanes(x, ld, F, t.coef.data(), acc, bad);
      for (Eigen::Index c = 0; c < kMaxClasses; ++c) std::copy(acc[c], acc[c] + lanes, &tile.at(ll, c, n0));
      if (first) std::copy(bad, bad + lanes, tile.bad.begin() + n0);
    }
    if (first) {
      std::copy(ll.begin(), ll.end(), tile.jll.begin());
    } else {
      for (std::size_t j = 0; j < ll.size(); ++j) tile.jll[j] = LogAddExp(tile.jll[j], ll[j]);
    }
    first = false;
  }
  if (first) TableFor(g, intensity);  // throws: the model has no cells at that intensity
  for (Eigen::Index c = 0; c < kMaxClasses; ++c) {
    const double prior = c < C ? log_prior_[static_cast<std::size_t>(classes_[static_cast<std::size_t>(c)])] : kNegInf;
    for (Eigen::Index n = 0; n < tile.rows; ++n) tile.at(tile.jll, c, n) += prior;
  }
}

std::vector<Emotion> GaussianNaiveBayes::PredictBatch(const Eigen::MatrixXd& X, Gender gender, Intensity intensity) const {
  CheckColumns(X, model_.num_faps());
  const Eigen::Index C = static_cast<Eigen::Index>(classes_.size());
  std::vector<Emotion> out(static_cast<std::size_t>(X.rows()));
  Tile tile(X.cols());
  for (Eigen::Index r0 = 0; r0 < X.rows(); r0 += tile.capacity) {
    ScoreTile(X, r0, gender, intensity, tile);
    for (Eigen::Index n = 0; n < tile.rows; ++n) {
      double top = 0;
      const Eigen::Index best = tile.Best(C, n, top);
      out[static_cast<std::size_t>(r0 + n)] = tile.Unscorable(n, top) ? Classify(X.row(r0 + n).transpose(), gender, intensity).emotion
                                                                      : classes_[static_cast<std::size_t>(best)];
    }
  }
  return out;
}

void GaussianNaiveBayes::ClassifyBatch(const Eigen::MatrixXd& X, Gender gender, Intensity intensity, std::vector<Prediction>& out) const {
  CheckColumns(X, model_.num_faps());
  const Eigen::Index C = static_cast<Eigen::Index>(classes_.size());
  out.resize(static_cast<std::size_t>(X.rows()));
  Tile tile(X.cols());
  for (Eigen::Index r0 = 0; r0 < X.rows(); r0 += tile.capacity) {
    ScoreTile(X, r0, gender, intensity, tile);
    for (Eigen::Index n = 0; n < tile.rows; ++n) {
      Prediction& p = out[static_cast<std::size_t>(r0 + n)];
      double top = 0;
      const Eigen::Index best = tile.Best(C, n, top);
      if (tile.Unscorable(n, top)) {
        p = Classify(X.row(r0 + n).transpose(), gender, intensity);
        continue;
      }
      if (!std::isfinite(top)) throw InputError(where_, "no class of the model can score this sample");
      // Log-sum-exp shifted by the maximum; each exp serves the sum and the posterior.
      p.log_posterior.fill(kNegInf);
      p.posterior.fill(0.0);
      double sum = 0.0;
      for (Eigen::Index c = 0; c < C; ++c) {
        const auto e = static_cast<std::size_t>(classes_[static_cast<std::size_t>(c)]);
        p.posterior[e] = std::exp(tile.at(tile.jll, c, n) - top);
        sum += p.posterior[e];
      }
      const double log_sum = std::log(sum), inv_sum = 1.0 / sum;
      for (Eigen::Index c = 0; c < C; ++c) {
        const auto e = static_cast<std::size_t>(classes_[static_cast<std::size_t>(c)]);
        p.log_posterior[e] = tile.at(tile.jll, c, n) - top - log_sum;
        p.posterior[e] *= inv_sum;
      }
      p.emotion = classes_[static_cast<std::size_t>(best)];
      if (intensity != Intensity::kUnknown) {
        p.intensity = intensity;
      } else {
        const double mild = tile.scored[0] ? tile.at(tile.by_intensity[0], best, n) : kNegInf;
        const double strong = tile.scored[1] ? tile.at(tile.by_intensity[1], best, n) : kNegInf;
        p.intensity = mild > strong ? Intensity::kMild : Intensity::kStrong;
      }
    }
  }
}

namespace {
// The rows x[members[r]] as a column-major matrix, filled in blocks of rows
// so that reads and writes both stay in the cache (a plain row by row fill
// touches a cache line per value once X outgrows L2).
Eigen::MatrixXd GatherRows(const std::vector<const Eigen::VectorXd*>& x, const std::vector<std::size_t>& members, Eigen::Index F) {
  const std::size_t N = members.size();
  for (std::size_t k : members) {
    if (x[k]->size() != F) throw std::invalid_argument("ClassifyMany: expected " + std::to_string(F) + " FAP values, got " + std::to_string(x[k]->size()));
  }
  Eigen::MatrixXd X(static_cast<Eigen::Index>(N), F);
  constexpr std::size_t kBlock = 64;
  for (std::size_t r0 = 0; r0 < N; r0 += kBlock) {
    const std::size_t r1 = std::min(N, r0 + kBlock);
    for (Eigen::Index f = 0; f < F; ++f) {
      double* column = X.col(f).data();
      for (std::size_t r = r0; r < r1; ++r) column[r] = (*x[members[r]])[f];
    }
  }
  return X;
}
}  // namespace

void ClassifyMany(const GaussianNaiveBayes& nb, const std::vector<const Eigen::VectorXd*>& x, const std::vector<Gender>& genders,
                  const std::vector<Intensity>& intensities, std::vector<Prediction>& out, std::vector<std::string>& failed) {
  out.assign(x.size(), Prediction{});
  failed.assign(x.size(), std::string());
  std::map<std::pair<Gender, Intensity>, std::vector<std::size_t>> groups;
  for (std::size_t k = 0; k < x.size(); ++k) groups[{genders[k], intensities[k]}].push_back(k);
  const Eigen::Index F = nb.model().num_faps();
  std::vector<Prediction> batch;
  for (const auto& [labels, members] : groups) {
    // One group (the usual case: every sample has the same labels) is classified straight into out.
    std::vector<Prediction>& target = groups.size() == 1 ? out : batch;
    try {
      nb.ClassifyBatch(GatherRows(x, members, F), labels.first, labels.second, target);
    } catch (const InputError& e) {
      for (std::size_t k : members) failed[k] = e.what();
      if (&target == &out) out.assign(x.size(), Prediction{});
      continue;
    }
    if (&target != &out) {
      for (std::size_t r = 0; r < members.size(); ++r) out[members[r]] = batch[r];
    }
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

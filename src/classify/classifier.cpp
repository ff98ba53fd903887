#include "classify/classifier.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "classify/naive_bayes.hpp"
#include "classify/regularized.hpp"
#include "classify/shared_covariance.hpp"
#include "core/error.hpp"
#include "core/parallel.hpp"
#include "mpeg4/faps.hpp"

namespace fapbayes {

namespace {
constexpr double kNegInf = -std::numeric_limits<double>::infinity();
// Rows a task of a batch takes (below two of them, the batch runs on one thread).
constexpr Eigen::Index kTaskRows = 16384;
// Rows scored together: the block's share of X (rows x FAPs doubles) stays near 128 KiB, in cache for both intensities.
Eigen::Index BlockRows(Eigen::Index faps) { return std::max<Eigen::Index>(8, 16384 / std::max<Eigen::Index>(faps, 1) / 8 * 8); }
}  // namespace

double LogSumExp(const Eigen::VectorXd& v) {
  if (v.size() == 0) return kNegInf;
  const double m = v.maxCoeff();
  if (!std::isfinite(m)) return m;
  return m + std::log((v.array() - m).exp().sum());
}

double LogAddExp(double a, double b) {
  const double m = std::max(a, b);
  return std::isfinite(m) ? m + std::log(std::exp(a - m) + std::exp(b - m)) : m;
}

Classifier::Classifier(const Model& model, std::shared_ptr<const ClassConditional> observation, ClassifierOptions options, std::string where)
    : model_(model), observation_(std::move(observation)), options_(options), where_(std::move(where)), classes_(model.Emotions()) {
  if (!observation_) throw std::invalid_argument("Classifier: no observation model");
  if (classes_.empty()) throw InputError(where_, "the model has no cells: nothing to classify with");
  log_prior_.fill(kNegInf);
  if (options_.variance == VarianceEstimate::kMaximumLikelihood && !model_.has_counts()) {
    throw InputError(where_, "the model records no training counts, which the maximum-likelihood variance needs (its standard deviations are used as they are: the sample variance)");
  }
  if (options_.trained_priors) {
    if (!model_.has_counts()) throw InputError(where_, "the model records no training counts, which trained priors need (uniform priors work)");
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
  intensityless_.assign(classes_.size(), false);
  for (std::size_t c = 0; c < classes_.size(); ++c) {
    bool with_intensity = false;
    for (CellGender g : kCellGenders) {
      for (Intensity i : kCellIntensities) with_intensity = with_intensity || model_.FindCell({classes_[c], g, i}) != nullptr;
    }
    intensityless_[c] = !with_intensity;
    std::array<double, 2> w{};
    for (Intensity i : kCellIntensities) {
      bool has = false;
      for (CellGender g : kCellGenders) has = has || ClassCell(model_, classes_[c], g, i) != nullptr;
      // only the intensities the model can score (a neutral cell serves a mild that no other class has)
      w[IntensityIndex(i)] = has && UsableIntensity(i) ? 1.0 : 0.0;
    }
    // Trained weights for a class with intensities; a class without (its
    // one cell serves both) weighs them equally.
    if (model_.has_counts() && with_intensity) {
      for (Intensity i : kCellIntensities) {
        const auto it = model_.counts().find({classes_[c], i});
        const std::size_t k = IntensityIndex(i);
        w[k] = w[k] > 0 && it != model_.counts().end() ? it->second : 0.0;
      }
    }
    const double sum = w[0] + w[1];
    for (std::size_t k = 0; k < 2; ++k) log_intensity_weight_[c][k] = sum > 0 && w[k] > 0 ? std::log(w[k] / sum) : kNegInf;
  }
  std::vector<Intensity> usable;
  for (Intensity i : kCellIntensities) {
    if (UsableIntensity(i)) usable.push_back(i);
  }
  if (usable.size() == 1) {
    bool all_one = true;
    for (std::size_t c = 0; c < classes_.size(); ++c) all_one = all_one && log_intensity_weight_[c][IntensityIndex(usable[0])] == 0.0;
    if (all_one) sole_intensity_ = usable[0];
  }
}

double Classifier::LogIntensityWeight(Emotion e, Intensity i) const {
  if (i != Intensity::kMild && i != Intensity::kStrong) throw std::invalid_argument("Classifier::LogIntensityWeight: expected mild or strong, got " + std::string(Name(i)));
  for (std::size_t c = 0; c < classes_.size(); ++c) {
    if (classes_[c] == e) return log_intensity_weight_[c][IntensityIndex(i)];
  }
  throw std::invalid_argument("Classifier::LogIntensityWeight: the model has no class " + std::string(Name(e)));
}

Intensity Classifier::AsGiven(Intensity i) const {
  if (i == Intensity::kNone) i = Intensity::kUnknown;
  return i == Intensity::kUnknown && sole_intensity_ ? *sole_intensity_ : i;
}

std::vector<Intensity> Classifier::IntensitiesFor(Intensity intensity) const {
  std::vector<Intensity> out;
  for (Intensity i : kCellIntensities) {
    if ((intensity == Intensity::kUnknown || i == intensity) && UsableIntensity(i)) out.push_back(i);
  }
  if (out.empty()) {
    std::string have;
    for (Intensity i : kCellIntensities) {
      if (UsableIntensity(i)) have = std::string(Name(i));
    }
    throw InputError(where_, "the model has no " + std::string(Name(intensity)) + " cells of 2 or more samples" +
                                 (have.empty() ? std::string(" (none at any intensity)") : " (it has " + have + " ones)"));
  }
  return out;
}

void Classifier::CheckColumns(Eigen::Index columns, const char* function) const {
  if (columns != model_.num_faps()) {
    throw std::invalid_argument(std::string(function) + ": expected " + std::to_string(model_.num_faps()) + " FAP values, got " + std::to_string(columns));
  }
}

std::size_t Classifier::Normalise(const double* jll, std::ptrdiff_t stride, Prediction& p) const {
  const std::size_t C = classes_.size();
  std::size_t best = 0;
  double top = jll[0];
  for (std::size_t c = 1; c < C; ++c) {
    if (jll[static_cast<std::ptrdiff_t>(c) * stride] > top) top = jll[static_cast<std::ptrdiff_t>(c) * stride], best = c;
  }
  if (!std::isfinite(top)) throw InputError(where_, "no class of the model can score this sample");
  // Log-sum-exp shifted by the maximum; each exp serves the sum and the posterior.
  p.log_posterior.fill(kNegInf);
  p.posterior.fill(0.0);
  double sum = 0.0;
  for (std::size_t c = 0; c < C; ++c) {
    const auto e = static_cast<std::size_t>(classes_[c]);
    p.posterior[e] = std::exp(jll[static_cast<std::ptrdiff_t>(c) * stride] - top);
    sum += p.posterior[e];
  }
  const double log_sum = std::log(sum), inv_sum = 1.0 / sum;
  for (std::size_t c = 0; c < C; ++c) {
    const auto e = static_cast<std::size_t>(classes_[c]);
    p.log_posterior[e] = jll[static_cast<std::ptrdiff_t>(c) * stride] - top - log_sum;
    p.posterior[e] *= inv_sum;
  }
  p.emotion = classes_[best];
  return best;
}

Prediction Classifier::Classify(const Eigen::VectorXd& x, Gender gender, Intensity given) const {
  const Intensity intensity = AsGiven(given);
  CheckColumns(x.size(), "Classifier::Classify");
  for (Eigen::Index f = 0; f < x.size(); ++f) {
    if (std::isinf(x[f])) {
      throw InputError(where_, "the value of " + FapColumnName(model_.faps()[static_cast<std::size_t>(f)]) + " is " + (x[f] > 0 ? "+inf" : "-inf") +
                                   ": expected a finite number of FAPU, or NaN where the FAP is unavailable");
    }
  }
  const CellGender g = ToCellGender(gender);
  const std::size_t C = classes_.size();
  std::array<double, kNumEmotions> jll;
  jll.fill(kNegInf);
  // Per class, the weighted log-likelihood at each intensity (for the predicted intensity).
  std::vector<std::array<double, 2>> by_intensity(C, {kNegInf, kNegInf});
  for (Intensity i : IntensitiesFor(intensity)) {
    const Eigen::VectorXd ll = observation_->LogLikelihoods(g, i, x);
    if (ll.size() != static_cast<Eigen::Index>(C)) throw std::logic_error("Classifier::Classify: the observation model gave " + std::to_string(ll.size()) + " classes");
    const std::size_t k = IntensityIndex(i);
    for (std::size_t c = 0; c < C; ++c) {
      const double term = (intensity == Intensity::kUnknown ? log_intensity_weight_[c][k] : 0.0) + ll[static_cast<Eigen::Index>(c)];
      by_intensity[c][k] = term;
      jll[c] = LogAddExp(jll[c], term);
    }
  }
  for (std::size_t c = 0; c < C; ++c) jll[c] += log_prior_[static_cast<std::size_t>(classes_[c])];
  Prediction p;
  const std::size_t best = Normalise(jll.data(), 1, p);
  p.intensity = PredictedIntensity(best, intensity, by_intensity[best][0], by_intensity[best][1]);
  return p;
}

// The scores of one block of rows: per intensity k (0 mild, 1 strong) the
// weighted log-likelihoods ll[k], and the joint ones with the priors, each
// class-major: [c * ld + n].
struct Classifier::Block {
  // Buffers for `rows` rows at most (left uninitialised: every use writes first).
  Block(Eigen::Index C, Eigen::Index rows)
      : ld(rows), ll{Buffer(C * ld), Buffer(C * ld)}, jll(Buffer(C * ld)), top(Buffer(ld)), check(Buffer(ld)), best(new int[static_cast<std::size_t>(ld)]) {}
  static std::unique_ptr<double[]> Buffer(Eigen::Index n) { return std::unique_ptr<double[]>(new double[static_cast<std::size_t>(n)]); }
  double& at(const std::unique_ptr<double[]>& v, Eigen::Index c, Eigen::Index n) const { return v[static_cast<std::size_t>(c * ld + n)]; }
  Eigen::Index ld, rows = 0;
  std::array<std::unique_ptr<double[]>, 2> ll;
  std::array<bool, 2> scored{};
  std::unique_ptr<double[]> jll;
  std::unique_ptr<double[]> top, check;  // labels only: per row the best score, and NaN where a score is NaN
  std::unique_ptr<int[]> best;
};

void Classifier::ScoreRows(const SampleMatrix& X, Eigen::Index r0, Eigen::Index rows, CellGender g, Intensity intensity, const std::vector<Intensity>& scored,
                           Block& b) const {
  const auto C = static_cast<Eigen::Index>(classes_.size());
  b.rows = rows;
  b.scored = {false, false};
  // One intensity: a term common to the classes cancels in the posteriors,
  // and the scores with the priors are all there is to keep.
  const bool common_dropped = intensity != Intensity::kUnknown;
  std::array<double, kNumEmotions> offset{};
  if (common_dropped) {
    for (Eigen::Index c = 0; c < C; ++c) offset[static_cast<std::size_t>(c)] = log_prior_[static_cast<std::size_t>(classes_[static_cast<std::size_t>(c)])];
    observation_->ScoreBlock(X, r0, rows, g, scored.front(), true, offset.data(), b.jll.get(), b.ld);
    return;
  }
  for (Intensity i : scored) {
    const std::size_t k = IntensityIndex(i);
    for (Eigen::Index c = 0; c < C; ++c) offset[static_cast<std::size_t>(c)] = log_intensity_weight_[static_cast<std::size_t>(c)][k];
    observation_->ScoreBlock(X, r0, b.rows, g, i, false, offset.data(), b.ll[k].get(), b.ld);
    b.scored[k] = true;
  }
  for (Eigen::Index c = 0; c < C; ++c) {
    const double prior = log_prior_[static_cast<std::size_t>(classes_[static_cast<std::size_t>(c)])];
    double* out = &b.at(b.jll, c, 0);
    if (b.scored[0] && b.scored[1]) {
      const double* mild = &b.at(b.ll[0], c, 0);
      const double* strong = &b.at(b.ll[1], c, 0);
      for (Eigen::Index n = 0; n < b.rows; ++n) out[n] = LogAddExp(mild[n], strong[n]) + prior;
    } else {
      const double* one = &b.at(b.ll[b.scored[0] ? 0 : 1], c, 0);
      for (Eigen::Index n = 0; n < b.rows; ++n) out[n] = one[n] + prior;
    }
  }
}

template <typename Fn>
void Classifier::ForBlocks(const SampleMatrix& X, Fn&& fn) const {
  const auto C = static_cast<Eigen::Index>(classes_.size());
  const auto tasks = static_cast<std::size_t>((X.rows() + kTaskRows - 1) / kTaskRows);
  ParallelFor(tasks, X.rows() >= 2 * kTaskRows ? 0 : 1, [&](std::size_t t) {
    const Eigen::Index t0 = static_cast<Eigen::Index>(t) * kTaskRows, t1 = std::min(X.rows(), t0 + kTaskRows);
    Block b(C, std::min(BlockRows(X.cols()), (t1 - t0 + 7) / 8 * 8));
    for (Eigen::Index r0 = t0; r0 < t1; r0 += b.ld) fn(r0, std::min(b.ld, t1 - r0), b);
  });
}

void Classifier::ClassifyBatch(const SampleMatrix& X, Gender gender, Intensity given, std::vector<Prediction>& out) const {
  const Intensity intensity = AsGiven(given);
  CheckColumns(X.cols(), "Classifier::ClassifyBatch");
  const CellGender g = ToCellGender(gender);
  const auto C = static_cast<Eigen::Index>(classes_.size());
  out.resize(static_cast<std::size_t>(X.rows()));
  if (X.rows() == 0) return;
  const std::vector<Intensity> scored = IntensitiesFor(intensity);
  ForBlocks(X, [&](Eigen::Index r0, Eigen::Index rows, Block& b) {
    ScoreRows(X, r0, rows, g, intensity, scored, b);
    for (Eigen::Index n = 0; n < b.rows; ++n) {
      Prediction& p = out[static_cast<std::size_t>(r0 + n)];
      const double* jll = &b.at(b.jll, 0, n);
      double top = jll[0];
      bool nan = std::isnan(top);
      for (Eigen::Index c = 1; c < C; ++c) {
        const double v = jll[c * b.ld];
        nan = nan || std::isnan(v);
        top = std::max(top, v);
      }
      if (nan || !std::isfinite(top)) {  // an unavailable value: the exact marginal (or the error of an infinite one)
        p = Classify(X.row(r0 + n).transpose(), gender, intensity);
        continue;
      }
      const auto best = static_cast<Eigen::Index>(Normalise(jll, b.ld, p));
      p.intensity = PredictedIntensity(static_cast<std::size_t>(best), intensity, b.scored[0] ? b.at(b.ll[0], best, n) : kNegInf,
                                       b.scored[1] ? b.at(b.ll[1], best, n) : kNegInf);
    }
  });
}

std::vector<Emotion> Classifier::PredictBatch(const SampleMatrix& X, Gender gender, Intensity given) const {
  const Intensity intensity = AsGiven(given);
  CheckColumns(X.cols(), "Classifier::PredictBatch");
  const CellGender g = ToCellGender(gender);
  const auto C = static_cast<Eigen::Index>(classes_.size());
  std::vector<Emotion> out(static_cast<std::size_t>(X.rows()));
  if (X.rows() == 0) return out;
  const std::vector<Intensity> scored = IntensitiesFor(intensity);
  ForBlocks(X, [&](Eigen::Index r0, Eigen::Index rows, Block& b) {
    ScoreRows(X, r0, rows, g, intensity, scored, b);
    // The best class of every row, a class at a time (vectorised over the rows);
    // `check` turns non-finite where a score is NaN or the best one is not finite.
    double* top = b.top.get();
    double* check = b.check.get();
    int* best = b.best.get();
    std::copy(b.jll.get(), b.jll.get() + rows, top);
    std::fill(check, check + rows, 0.0);
    std::fill(best, best + rows, 0);
    for (Eigen::Index c = 1; c < C; ++c) {
      const double* v = &b.at(b.jll, c, 0);
      const int ci = static_cast<int>(c);
      for (Eigen::Index n = 0; n < rows; ++n) {
        const bool better = v[n] > top[n];
        best[n] = better ? ci : best[n];
        top[n] = better ? v[n] : top[n];
        check[n] += v[n] * 0.0;
      }
    }
    for (Eigen::Index n = 0; n < rows; ++n) {
      out[static_cast<std::size_t>(r0 + n)] = std::isfinite(check[n] + top[n]) ? classes_[static_cast<std::size_t>(best[n])]
                                                                                : Classify(X.row(r0 + n).transpose(), gender, intensity).emotion;
    }
  });
  return out;
}

const Prediction& RowPredictions::prediction(std::size_t k) const {
  if (!ok(k)) throw std::logic_error("RowPredictions::prediction: row " + std::to_string(k) + " failed: " + errors_[k]);
  return predictions_[k];
}

std::size_t RowPredictions::failed() const {
  std::size_t n = 0;
  for (const auto& e : errors_) n += !e.empty();
  return n;
}

std::unique_ptr<Classifier> MakeClassifier(const Model& model, const ClassifierOptions& options, const std::string& where) {
  const Covariance c = options.covariance ? *options.covariance : model.has_scatter() ? Covariance::kShared : Covariance::kDiagonal;
  std::shared_ptr<const ClassConditional> observation;
  if (c == Covariance::kShared) {
    observation = std::make_shared<SharedGaussians>(model, options, where);
  } else if (c == Covariance::kRda) {
    observation = std::make_shared<RegularizedGaussians>(model, options, where);
  } else {
    observation = std::make_shared<DiagonalGaussians>(model, options);
  }
  return std::make_unique<Classifier>(model, std::move(observation), options, where);
}

namespace {
// The rows of `members` as a column-major matrix, filled in blocks of rows
// so that reads and writes both stay in the cache (a plain row by row fill
// touches a cache line per value once X outgrows L2).
Eigen::MatrixXd GatherRows(const std::vector<ClassifierInput>& samples, const std::vector<std::size_t>& members, Eigen::Index F) {
  const std::size_t N = members.size();
  for (std::size_t k : members) {
    if (samples[k].values->size() != F) {
      throw std::invalid_argument("ClassifyMany: expected " + std::to_string(F) + " FAP values, got " + std::to_string(samples[k].values->size()));
    }
  }
  Eigen::MatrixXd X(static_cast<Eigen::Index>(N), F);
  constexpr std::size_t kBlock = 64;
  for (std::size_t r0 = 0; r0 < N; r0 += kBlock) {
    const std::size_t r1 = std::min(N, r0 + kBlock);
    for (Eigen::Index f = 0; f < F; ++f) {
      double* column = X.col(f).data();
      for (std::size_t r = r0; r < r1; ++r) column[r] = (*samples[members[r]].values)[f];
    }
  }
  return X;
}
}  // namespace

RowPredictions ClassifyMany(const Classifier& classifier, const std::vector<ClassifierInput>& samples) {
  RowPredictions result;
  result.Reset(samples.size());
  std::map<std::pair<Gender, Intensity>, std::vector<std::size_t>> groups;
  for (std::size_t k = 0; k < samples.size(); ++k) groups[{samples[k].gender, samples[k].intensity}].push_back(k);
  const Eigen::Index F = classifier.model().num_faps();
  std::vector<Prediction> batch;
  for (const auto& [labels, members] : groups) {
    // One group (the usual case: every sample has the same labels) is classified straight into place.
    std::vector<Prediction>& target = groups.size() == 1 ? result.mutable_predictions() : batch;
    try {
      classifier.ClassifyBatch(GatherRows(samples, members, F), labels.first, labels.second, target);
    } catch (const InputError& e) {
      if (&target == &result.mutable_predictions()) target.assign(samples.size(), Prediction{});
      for (std::size_t k : members) result.SetError(k, e.what());
      continue;
    }
    if (&target != &result.mutable_predictions()) {
      for (std::size_t r = 0; r < members.size(); ++r) result.mutable_predictions()[members[r]] = batch[r];
    }
  }
  return result;
}

}  // namespace fapbayes

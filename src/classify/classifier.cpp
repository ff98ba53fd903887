#include "classify/classifier.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "classify/naive_bayes.hpp"
#include "classify/shared_covariance.hpp"
#include "core/error.hpp"
#include "core/text.hpp"
#include "mpeg4/faps.hpp"

namespace fapbayes {

namespace {
constexpr double kNegInf = -std::numeric_limits<double>::infinity();
constexpr double kMinVarianceFloor = 1e-12;  // FAPU^2

bool Usable(const std::optional<FapStats>& s) { return s && (s->n >= 2 || s->n == 0); }
}  // namespace

std::string_view Name(Covariance c) { return c == Covariance::kShared ? "shared" : "diagonal"; }

std::optional<Covariance> ParseCovariance(std::string_view text) {
  const std::string t = ToLower(text);
  if (t == "shared") return Covariance::kShared;
  if (t == "diagonal") return Covariance::kDiagonal;
  return std::nullopt;
}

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

Classifier::Classifier(const Model& model, ClassifierOptions options, std::string where)
    : model_(model), options_(options), where_(std::move(where)), classes_(model.Emotions()) {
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
      for (CellGender g : kCellGenders) has = has || ClassCell(classes_[c], g, i) != nullptr;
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

const Model::Cell* Classifier::ClassCell(Emotion e, CellGender g, Intensity i) const {
  if (const Model::Cell* cell = model_.FindCell({e, g, i})) return cell;
  return model_.FindCell({e, g, Intensity::kNone});
}

std::string Classifier::Description() const {
  return covariance() == Covariance::kShared ? "Gaussian Bayes, one covariance per intensity shared by the classes (OAS-shrunk)"
                                             : "Gaussian naive Bayes (diagonal covariance)";
}

Classifier::Moments Classifier::ClassMoments(CellGender g, Intensity i) const {
  const int C = static_cast<int>(classes_.size()), F = model_.num_faps();
  Moments m;
  m.mean = Eigen::MatrixXd::Zero(C, F);
  m.variance = Eigen::MatrixXd::Ones(C, F);
  Eigen::MatrixXi present = Eigen::MatrixXi::Zero(C, F);
  m.has_class.assign(static_cast<std::size_t>(C), false);
  std::vector<FapStats> pooled(static_cast<std::size_t>(F));
  for (int c = 0; c < C; ++c) {
    const Emotion e = classes_[static_cast<std::size_t>(c)];
    const Model::Cell* own = g == CellGender::kMixt ? nullptr : ClassCell(e, g, i);
    const Model::Cell* mixt = ClassCell(e, CellGender::kMixt, i);
    m.has_class[static_cast<std::size_t>(c)] = own || mixt;
    for (int f = 0; f < F; ++f) {
      const std::optional<FapStats>* s = nullptr;
      if (own && Usable((*own)[static_cast<std::size_t>(f)])) s = &(*own)[static_cast<std::size_t>(f)];
      if (!s && mixt && Usable((*mixt)[static_cast<std::size_t>(f)])) s = &(*mixt)[static_cast<std::size_t>(f)];
      if (!s) continue;
      const FapStats& st = **s;
      present(c, f) = 1;
      m.mean(c, f) = st.mean;
      m.variance(c, f) = options_.variance == VarianceEstimate::kMaximumLikelihood ? st.MlVariance() : st.SampleVariance();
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
  m.epsilon = std::max(options_.var_smoothing * max_var, kMinVarianceFloor);
  m.used = Eigen::MatrixXd::Zero(C, F);
  for (int f = 0; f < F; ++f) {
    int have = 0;
    double mu = 0.0, second = 0.0;
    for (int c = 0; c < C; ++c) {
      if (!present(c, f)) continue;
      ++have;
      mu += m.mean(c, f);
      second += m.variance(c, f) + m.mean(c, f) * m.mean(c, f);
    }
    if (have == 0) continue;  // no class has this FAP: ignored
    mu /= have;
    const double background_var = std::max(second / have - mu * mu, 0.0);
    for (int c = 0; c < C; ++c) {
      if (!m.has_class[static_cast<std::size_t>(c)]) continue;
      m.used(c, f) = 1.0;
      if (!present(c, f)) {
        m.mean(c, f) = mu;
        m.variance(c, f) = background_var;
      }
    }
  }
  m.variance.array() += m.epsilon;
  return m;
}

bool Classifier::UsableIntensity(Intensity i) const {
  // A cell of that intensity with statistics of 2 or more samples (or imported ones, without counts).
  for (const auto& [key, cell] : model_.cells()) {
    if (key.intensity != i) continue;
    for (const auto& s : cell) {
      if (Usable(s)) return true;
    }
  }
  return false;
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
    const Eigen::VectorXd ll = LogLikelihoods(g, i, x);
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
  if (c == Covariance::kShared) return std::make_unique<SharedCovarianceBayes>(model, options, where);
  return std::make_unique<GaussianNaiveBayes>(model, options, where);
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

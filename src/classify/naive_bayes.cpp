#include "classify/naive_bayes.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "classify/nb_kernel.hpp"
#include "core/error.hpp"

namespace fapbayes {

using nb_kernel::kLanes;
using nb_kernel::kMaxClasses;

namespace {
constexpr double kNegInf = -std::numeric_limits<double>::infinity();
const double kLog2Pi = std::log(2.0 * M_PI);
}  // namespace

// Scores of one tile of rows: per class slot c and row n, at [c * capacity + n].
struct GaussianNaiveBayes::Tile {
  explicit Tile(Eigen::Index faps) : capacity(nb_kernel::TileRows(faps)), pad(static_cast<std::size_t>(faps * kLanes)) {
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

GaussianNaiveBayes::GaussianNaiveBayes(const Model& model, ClassifierOptions options, const std::string& where)
    : Classifier(model, options, where) {
  for (CellGender g : kCellGenders) {
    for (Intensity i : kCellIntensities) {
      if (UsableIntensity(i)) tables_.emplace(std::make_pair(g, i), BuildTable(g, i));
    }
  }
}

GaussianNaiveBayes::Table GaussianNaiveBayes::BuildTable(CellGender g, Intensity i) const {
  const Moments m = ClassMoments(g, i);
  const int C = static_cast<int>(classes().size()), F = model().num_faps();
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

const GaussianNaiveBayes::Table& GaussianNaiveBayes::TableFor(CellGender g, Intensity i) const {
  const auto it = tables_.find({g, i});
  if (it == tables_.end()) IntensitiesFor(i);  // throws: the model has no cells at that intensity
  return it->second;
}

Eigen::VectorXd GaussianNaiveBayes::LogLikelihoods(CellGender g, Intensity i, const Eigen::VectorXd& x) const {
  const Table& t = TableFor(g, i);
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

void GaussianNaiveBayes::ScoreTile(const SampleMatrix& X, Eigen::Index r0, Gender gender, Intensity intensity, Tile& tile) const {
  const Eigen::Index C = static_cast<Eigen::Index>(classes().size()), F = X.cols();
  const CellGender g = ToCellGender(gender);
  tile.rows = std::min(tile.capacity, X.rows() - r0);
  tile.scored = {false, false};
  bool first = true;
  for (Intensity i : IntensitiesFor(intensity)) {
    const Table& t = TableFor(g, i);
    const std::size_t k = IntensityIndex(i);
    std::vector<double>& ll = tile.by_intensity[k];
    tile.scored[k] = true;
    std::array<double, kMaxClasses> start = t.constant;
    if (intensity == Intensity::kUnknown) {
      for (Eigen::Index c = 0; c < C; ++c) start[static_cast<std::size_t>(c)] += log_intensity_weight(static_cast<std::size_t>(c), k);
    }
    for (Eigen::Index n0 = 0; n0 < tile.rows; n0 += kLanes) {
      const Eigen::Index lanes = std::min(kLanes, tile.rows - n0);
      Eigen::Index ld = 0;
      const double* x = nb_kernel::Lanes(X, r0 + n0, lanes, tile.pad, ld);
      double acc[kMaxClasses][kLanes], bad[kLanes] = {};
      for (Eigen::Index c = 0; c < kMaxClasses; ++c) std::fill(acc[c], acc[c] + kLanes, start[static_cast<std::size_t>(c)]);
      nb_kernel::ScoreLanes(x, ld, F, t.coef.data(), acc, bad);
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
  for (Eigen::Index c = 0; c < kMaxClasses; ++c) {
    const double prior = c < C ? log_prior(classes()[static_cast<std::size_t>(c)]) : kNegInf;
    for (Eigen::Index n = 0; n < tile.rows; ++n) tile.at(tile.jll, c, n) += prior;
  }
}

std::vector<Emotion> GaussianNaiveBayes::PredictBatch(const SampleMatrix& X, Gender gender, Intensity given) const {
  const Intensity intensity = AsGiven(given);
  CheckColumns(X.cols(), "GaussianNaiveBayes::PredictBatch");
  const Eigen::Index C = static_cast<Eigen::Index>(classes().size());
  std::vector<Emotion> out(static_cast<std::size_t>(X.rows()));
  Tile tile(X.cols());
  for (Eigen::Index r0 = 0; r0 < X.rows(); r0 += tile.capacity) {
    ScoreTile(X, r0, gender, intensity, tile);
    for (Eigen::Index n = 0; n < tile.rows; ++n) {
      double top = 0;
      const Eigen::Index best = tile.Best(C, n, top);
      out[static_cast<std::size_t>(r0 + n)] = tile.Unscorable(n, top) ? Classify(X.row(r0 + n).transpose(), gender, intensity).emotion
                                                                      : classes()[static_cast<std::size_t>(best)];
    }
  }
  return out;
}

void GaussianNaiveBayes::ClassifyBatch(const SampleMatrix& X, Gender gender, Intensity given, std::vector<Prediction>& out) const {
  const Intensity intensity = AsGiven(given);
  CheckColumns(X.cols(), "GaussianNaiveBayes::ClassifyBatch");
  out.resize(static_cast<std::size_t>(X.rows()));
  Tile tile(X.cols());
  for (Eigen::Index r0 = 0; r0 < X.rows(); r0 += tile.capacity) {
    ScoreTile(X, r0, gender, intensity, tile);
    for (Eigen::Index n = 0; n < tile.rows; ++n) {
      Prediction& p = out[static_cast<std::size_t>(r0 + n)];
      double top = 0;
      tile.Best(static_cast<Eigen::Index>(classes().size()), n, top);
      if (tile.Unscorable(n, top)) {
        p = Classify(X.row(r0 + n).transpose(), gender, intensity);
        continue;
      }
      const auto best = static_cast<Eigen::Index>(Normalise(&tile.at(tile.jll, 0, n), tile.capacity, p));
      const double mild = tile.scored[0] ? tile.at(tile.by_intensity[0], best, n) : kNegInf;
      const double strong = tile.scored[1] ? tile.at(tile.by_intensity[1], best, n) : kNegInf;
      p.intensity = PredictedIntensity(static_cast<std::size_t>(best), intensity, mild, strong);
    }
  }
}

GaussianNaiveBayes::Gaussians GaussianNaiveBayes::ClassGaussians(Emotion e, Gender gender, Intensity intensity) const {
  const Table& t = TableFor(ToCellGender(gender), intensity);
  for (std::size_t c = 0; c < classes().size(); ++c) {
    if (classes()[c] == e) return {t.mean.row(static_cast<Eigen::Index>(c)).transpose(), t.inv_var.row(static_cast<Eigen::Index>(c)).cwiseInverse().transpose()};
  }
  throw InputError(where(), "the model has no cells of " + std::string(Name(e)));
}

}  // namespace fapbayes

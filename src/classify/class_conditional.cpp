#include "classify/class_conditional.hpp"

#include <cmath>

#include "core/text.hpp"

namespace fapbayes {

std::string_view Name(Covariance c) { return c == Covariance::kShared ? "shared" : c == Covariance::kRda ? "rda" : "diagonal"; }

std::optional<Covariance> ParseCovariance(std::string_view text) {
  const std::string t = ToLower(text);
  if (t == "shared") return Covariance::kShared;
  if (t == "diagonal") return Covariance::kDiagonal;
  if (t == "rda") return Covariance::kRda;
  return std::nullopt;
}

ClassifierOptions ParseClassifierOptions(std::string_view covariance, std::string_view priors, double var_smoothing, std::string_view variance,
                                         double rda_alpha) {
  const auto found = [](std::string_view text) { return ", found '" + std::string(text) + "'"; };
  ClassifierOptions o;
  if (!covariance.empty()) {
    const std::optional<Covariance> c = ParseCovariance(covariance);
    if (!c) throw SettingError("covariance", "expected shared, diagonal or rda" + found(covariance));
    o.covariance = *c;
  }
  if (priors != "uniform" && priors != "trained") throw SettingError("priors", "expected uniform or trained" + found(priors));
  o.trained_priors = priors == "trained";
  if (!(var_smoothing >= 0) || !std::isfinite(var_smoothing)) {
    throw SettingError("var_smoothing", "expected a finite number >= 0, found " + FormatNumber(var_smoothing));
  }
  o.var_smoothing = var_smoothing;
  if (variance != "sample" && variance != "ml") throw SettingError("variance", "expected sample or ml" + found(variance));
  o.variance = variance == "ml" ? VarianceEstimate::kMaximumLikelihood : VarianceEstimate::kSample;
  if (!(rda_alpha > 0 && rda_alpha <= 1)) throw SettingError("rda_alpha", "expected a weight in (0, 1] (1: the shared covariance), found " + FormatNumber(rda_alpha));
  o.rda_alpha = rda_alpha;
  return o;
}

bool UsableStats(const std::optional<FapStats>& s) { return s && (s->n >= 2 || s->n == 0); }

bool UsableIntensity(const Model& model, Intensity i) {
  for (const auto& [key, cell] : model.cells()) {
    if (key.intensity != i) continue;
    for (const auto& s : cell) {
      if (UsableStats(s)) return true;
    }
  }
  return false;
}

const Model::Cell* ClassCell(const Model& model, Emotion e, CellGender g, Intensity i) {
  if (const Model::Cell* cell = model.FindCell({e, g, i})) return cell;
  return model.FindCell({e, g, Intensity::kNone});
}

Moments ClassMoments(const Model& model, const std::vector<Emotion>& classes, const ClassifierOptions& options, CellGender g, Intensity i) {
  const int C = static_cast<int>(classes.size()), F = model.num_faps();
  Moments m;
  m.mean = Eigen::MatrixXd::Zero(C, F);
  m.variance = Eigen::MatrixXd::Ones(C, F);
  Eigen::MatrixXi present = Eigen::MatrixXi::Zero(C, F);
  m.has_class.assign(static_cast<std::size_t>(C), false);
  std::vector<FapStats> pooled(static_cast<std::size_t>(F));
  for (int c = 0; c < C; ++c) {
    const Emotion e = classes[static_cast<std::size_t>(c)];
    const Model::Cell* own = g == CellGender::kMixt ? nullptr : ClassCell(model, e, g, i);
    const Model::Cell* mixt = ClassCell(model, e, CellGender::kMixt, i);
    m.has_class[static_cast<std::size_t>(c)] = own || mixt;
    for (int f = 0; f < F; ++f) {
      const std::optional<FapStats>* s = nullptr;
      if (own && UsableStats((*own)[static_cast<std::size_t>(f)])) s = &(*own)[static_cast<std::size_t>(f)];
      if (!s && mixt && UsableStats((*mixt)[static_cast<std::size_t>(f)])) s = &(*mixt)[static_cast<std::size_t>(f)];
      if (!s) continue;
      const FapStats& st = **s;
      present(c, f) = 1;
      m.mean(c, f) = st.mean;
      m.variance(c, f) = options.variance == VarianceEstimate::kMaximumLikelihood ? st.MlVariance() : st.SampleVariance();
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
  m.epsilon = std::max(options.var_smoothing * max_var, kMinVarianceFloor);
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

}  // namespace fapbayes

#include "synth/sampler.hpp"

#include <algorithm>

#include "core/error.hpp"
#include "model/covariance.hpp"
#include "mpeg4/faps.hpp"

namespace fapbayes {

FapDistribution DistributionFor(const Model& model, Emotion emotion, Gender gender, Intensity intensity, const std::string& where) {
  if (intensity == Intensity::kUnknown) throw InputError(where, "expected an intensity (mild or strong) to sample from");
  const Model::Cell* own = gender == Gender::kUnknown ? nullptr : model.FindCell({emotion, ToCellGender(gender), intensity});
  const Model::Cell* mixt = model.FindCell({emotion, CellGender::kMixt, intensity});
  if (!own && !mixt) {
    const std::vector<Emotion> have = model.Emotions();
    if (std::find(have.begin(), have.end(), emotion) == have.end()) {
      std::string names;
      for (Emotion e : have) names += (names.empty() ? "" : ", ") + std::string(Name(e));
      throw InputError(where, "the model has no " + std::string(Name(emotion)) + " cells at all (it has " + names + ")");
    }
    throw InputError(where, "the model has no cell for " + std::string(Name(emotion)) + " at intensity " + std::string(Name(intensity)));
  }
  const Eigen::Index F = model.num_faps();
  FapDistribution d{Eigen::VectorXd::Zero(F), Eigen::VectorXd::Zero(F), Eigen::VectorXd::Zero(F), Eigen::VectorXd::Zero(F), Eigen::MatrixXd()};
  for (Eigen::Index f = 0; f < F; ++f) {
    const std::optional<FapStats>* s = nullptr;
    if (own && (*own)[static_cast<std::size_t>(f)]) s = &(*own)[static_cast<std::size_t>(f)];
    if (!s && mixt && (*mixt)[static_cast<std::size_t>(f)]) s = &(*mixt)[static_cast<std::size_t>(f)];
    if (!s) continue;
    d.mean[f] = (*s)->mean;
    d.sd[f] = (*s)->sd;
    const int number = model.faps()[static_cast<std::size_t>(f)];
    const bool uni = number >= 1 && number <= kNumFaps && Fap(number).unidirectional;
    const Range r = VariationRange(d.mean[f], d.sd[f], uni);
    d.low[f] = r.low;
    d.high[f] = r.high;
  }
  // The neutral class (intensity none) is scored with the pooled covariance
  // of every intensity; it is drawn with the strong one's (the mild one's
  // in a model without strong cells).
  const Intensity pool = intensity != Intensity::kNone ? intensity : model.HasIntensity(Intensity::kStrong) ? Intensity::kStrong : Intensity::kMild;
  if (model.has_scatter()) d.lower = SharedCovarianceFactor(model, pool, where);
  return d;
}

Eigen::VectorXd SampleFaps(const FapDistribution& d, Random& rng, bool within_range) {
  Eigen::VectorXd x(d.mean.size());
  if (d.lower.size() > 0 && !within_range) {
    for (Eigen::Index f = 0; f < x.size(); ++f) x[f] = rng.Normal();
    return d.mean + d.lower * x;
  }
  for (Eigen::Index f = 0; f < x.size(); ++f) {
    if (d.sd[f] == 0.0) {
      x[f] = d.mean[f];
      continue;
    }
    double v = rng.Normal(d.mean[f], d.sd[f]);
    if (within_range) {
      // Rejection: the range holds at least about a third of the mass.
      int tries = 0;
      while ((v < d.low[f] || v > d.high[f]) && ++tries < 10000) v = rng.Normal(d.mean[f], d.sd[f]);
      if (v < d.low[f] || v > d.high[f]) v = rng.Uniform(d.low[f], d.high[f]);
    }
    x[f] = v;
  }
  return x;
}

}  // namespace fapbayes

// Running statistics of one FAP in one cell of the observation model.
//
// Kept as (n, mean, m2 = sum of squared deviations from the mean), so that
// cells trained on disjoint data merge exactly (Chan, Golub and LeVeque's
// pairwise update); sd is the sample standard deviation sqrt(m2 / (n - 1)),
// as the paper's and CK+'s statistics give it. Statistics imported without
// counts (the paper's Table 2) have n = 0 and only mean and sd; they cannot
// be merged.
#pragma once

#include <algorithm>
#include <cmath>

namespace fapbayes {

struct FapStats {
  double n = 0;     // sample count; 0 = unknown (imported without counts)
  double mean = 0;  // FAPU
  double m2 = 0;    // FAPU^2, sum of squared deviations (meaningful when n >= 1)
  double sd = 0;    // FAPU, sample standard deviation

  static FapStats FromMeanSd(double n, double mean, double sd) { return {n, mean, n >= 1 ? sd * sd * (n - 1) : 0.0, sd}; }
  bool has_counts() const { return n >= 1; }
  // Population (maximum-likelihood) variance m2 / n, as scikit-learn's GaussianNB uses.
  double MlVariance() const { return n >= 1 ? m2 / n : sd * sd; }
  double SampleVariance() const { return sd * sd; }
};

// Variation range of a FAP (paper, equations 1 and 2), FAPU:
// bidirectional [m - sd, m + sd]; unidirectional clipped at 0 on the side of
// the mean's sign: [max(0, m - sd), m + sd] for m >= 0, [m - sd, min(0, m + sd)]
// for m < 0.
struct Range {
  double low, high;
};
inline Range VariationRange(double mean, double sd, bool unidirectional) {
  if (!unidirectional) return {mean - sd, mean + sd};
  if (mean >= 0) return {std::max(0.0, mean - sd), mean + sd};
  return {mean - sd, std::min(0.0, mean + sd)};
}

// Exact merge of statistics of disjoint samples. A side with n = 0 (no
// samples, or imported without counts) gives the other side unchanged, so
// callers that must not drop statistics check has_counts() first
// (MergeModels does).
inline FapStats Merge(const FapStats& a, const FapStats& b) {
  if (a.n == 0) return b;
  if (b.n == 0) return a;
  FapStats out;
  out.n = a.n + b.n;
  const double delta = b.mean - a.mean;
  out.mean = a.mean + delta * b.n / out.n;
  out.m2 = a.m2 + b.m2 + delta * delta * a.n * b.n / out.n;
  out.sd = out.n >= 2 ? std::sqrt(out.m2 / (out.n - 1)) : 0.0;
  return out;
}

}  // namespace fapbayes

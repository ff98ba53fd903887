#include "model/train.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace fapbayes {

Trainer::Sums& Trainer::SumsFor(const CellKey& key) {
  auto it = sums_.find(key);
  if (it == sums_.end()) {
    const auto F = static_cast<Eigen::Index>(faps_.size());
    it = sums_.emplace(key, Sums{Eigen::ArrayXd::Zero(F), Eigen::ArrayXd::Zero(F), Eigen::ArrayXd::Zero(F), Eigen::ArrayXd::Zero(F)}).first;
  }
  return it->second;
}

bool Trainer::Add(std::optional<Emotion> emotion, Gender gender, Intensity intensity, const Eigen::VectorXd& values) {
  if (!emotion || intensity == Intensity::kUnknown) return false;
  if (values.size() != static_cast<Eigen::Index>(faps_.size())) {
    throw std::invalid_argument("Trainer::Add: expected " + std::to_string(faps_.size()) + " FAP values, got " + std::to_string(values.size()));
  }
  const bool complete = !values.hasNaN();
  const auto add = [&](const CellKey& key) {
    Sums& s = SumsFor(key);
    if (complete && s.every_shift) {  // the same sums as below, a whole row at a time, with no temporary
      s.n += 1;
      s.s1 += values.array() - s.shift;
      s.s2 += (values.array() - s.shift).square();
      return;
    }
    for (Eigen::Index c = 0; c < values.size(); ++c) {
      const double x = values[c];
      if (std::isnan(x)) continue;  // unavailable
      if (s.n[c] == 0) s.shift[c] = x;
      const double d = x - s.shift[c];
      s.n[c] += 1;
      s.s1[c] += d;
      s.s2[c] += d * d;
    }
    s.every_shift = (s.n > 0).all();
  };
  add({*emotion, CellGender::kMixt, intensity});
  if (gender != Gender::kUnknown) add({*emotion, ToCellGender(gender), intensity});
  counts_[{*emotion, intensity}] += 1.0;
  ++added_;
  return true;
}

Model Trainer::Finish(Provenance provenance) const {
  Model model(faps_);
  model.provenance = std::move(provenance);
  for (const auto& [key, s] : sums_) {
    model.MutableCell(key);
    for (Eigen::Index c = 0; c < s.n.size(); ++c) {
      const double n = s.n[c];
      if (n == 0) continue;
      FapStats st;
      st.n = n;
      st.mean = s.shift[c] + s.s1[c] / n;
      st.m2 = std::max(0.0, s.s2[c] - s.s1[c] * s.s1[c] / n);
      st.sd = n >= 2 ? std::sqrt(st.m2 / (n - 1)) : 0.0;
      model.SetStats(key, static_cast<int>(c), st);
    }
  }
  for (const auto& [key, n] : counts_) model.SetCount(key.first, key.second, n);
  return model;
}

}  // namespace fapbayes

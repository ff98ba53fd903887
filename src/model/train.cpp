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

namespace {
constexpr Eigen::Index kBlock = 64;
}

Trainer::Scatter& Trainer::ScatterFor(const CellKey& key) {
  auto it = scatters_.find(key);
  if (it == scatters_.end()) {
    const auto F = static_cast<Eigen::Index>(faps_.size());
    Scatter s;
    s.mean = Eigen::VectorXd::Zero(F);
    s.scatter = Eigen::MatrixXd::Zero(F, F);
    s.block.resize(kBlock, F);
    it = scatters_.emplace(key, std::move(s)).first;
  }
  return it->second;
}

void Trainer::Scatter::Flush() {
  if (filled == 0) return;
  const auto rows = block.topRows(filled);
  const Eigen::RowVectorXd block_mean = rows.colwise().mean();
  const Eigen::MatrixXd centred = rows.rowwise() - block_mean;
  const double nb = static_cast<double>(filled), total = n + nb;
  const Eigen::VectorXd d = block_mean.transpose() - mean;
  scatter.noalias() += centred.transpose() * centred;
  scatter.noalias() += (n * nb / total) * d * d.transpose();
  mean += d * (nb / total);
  n = total;
  filled = 0;
}

bool Trainer::Add(std::optional<Emotion> emotion, Gender gender, Intensity intensity, const Eigen::VectorXd& values) {
  if (emotion == Emotion::kNeutral) intensity = Intensity::kNone;  // the neutral class has no intensity
  if (!emotion || (intensity != Intensity::kMild && intensity != Intensity::kStrong && intensity != Intensity::kNone)) return false;
  if (values.size() != static_cast<Eigen::Index>(faps_.size())) {
    throw std::invalid_argument("Trainer::Add: expected " + std::to_string(faps_.size()) + " FAP values, got " + std::to_string(values.size()));
  }
  const bool complete = !values.hasNaN();
  if (!complete && with_scatter_) {  // left out: a covariance needs complete rows (see the header)
    ++incomplete_;
    return true;
  }
  const auto add = [&](const CellKey& key) {
    if (with_scatter_) {
      Scatter& sc = ScatterFor(key);
      sc.block.row(sc.filled++) = values.transpose();
      if (sc.filled == kBlock) sc.Flush();
    }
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
  incomplete_ += !complete;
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
    const auto sc = scatters_.find(key);
    if (sc == scatters_.end()) continue;
    Scatter done = sc->second;
    done.Flush();
    for (Eigen::Index c = 0; c < s.n.size(); ++c) {
      FapStats st{done.n, done.mean[c], std::max(0.0, done.scatter(c, c)), 0.0};
      st.sd = st.n >= 2 ? std::sqrt(st.m2 / (st.n - 1)) : 0.0;
      model.SetStats(key, static_cast<int>(c), st);
    }
    model.SetScatter(key, done.scatter);
  }
  for (const auto& [key, n] : counts_) model.SetCount(key.first, key.second, n);
  return model;
}

}  // namespace fapbayes

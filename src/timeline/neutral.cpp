#include "timeline/neutral.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "core/error.hpp"
#include "measure/measure.hpp"

namespace fapbayes {

NeutralSpec ParseNeutralSpec(const std::string& text) {
  NeutralSpec s;
  if (text == "auto") return s;
  if (text == "mean") {
    s.kind = NeutralSpec::Kind::kMean;
    return s;
  }
  if (text == "first") {
    s.kind = NeutralSpec::Kind::kFirst;
    return s;
  }
  if (text.rfind("first:", 0) == 0) {
    const std::string k = text.substr(6);
    int n = 0;
    std::size_t used = 0;
    try {
      n = std::stoi(k, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != k.size() || n < 1) throw UsageError("the neutral reference first:K needs a whole number K >= 1, found \"" + k + "\"");
    s.kind = NeutralSpec::Kind::kFirst;
    s.first = n;
    return s;
  }
  if (text.empty()) throw UsageError("the neutral reference: expected first, first:K, mean, auto or a landmark file, found nothing");
  s.kind = NeutralSpec::Kind::kFile;
  s.file = text;
  return s;
}

std::string ToString(const NeutralSpec& spec) {
  switch (spec.kind) {
    case NeutralSpec::Kind::kAuto: return "auto";
    case NeutralSpec::Kind::kMean: return "mean";
    case NeutralSpec::Kind::kFirst: return spec.first == 1 ? "first" : "first:" + std::to_string(spec.first);
    case NeutralSpec::Kind::kFile: return spec.file;
  }
  return "?";
}

std::vector<std::size_t> NeutralFrames(const std::vector<double>& p_neutral) {
  std::vector<std::pair<double, std::size_t>> scored;
  for (std::size_t k = 0; k < p_neutral.size(); ++k) {
    if (!std::isnan(p_neutral[k])) scored.push_back({p_neutral[k], k});
  }
  std::vector<std::size_t> chosen;
  for (const auto& [p, k] : scored) {
    if (p >= 0.5) chosen.push_back(k);
  }
  if (chosen.empty() && !scored.empty()) {
    std::sort(scored.begin(), scored.end(), [](const auto& a, const auto& b) { return a.first > b.first || (a.first == b.first && a.second < b.second); });
    const std::size_t n = std::max<std::size_t>(1, scored.size() / 10);
    for (std::size_t j = 0; j < n; ++j) chosen.push_back(scored[j].second);
    std::sort(chosen.begin(), chosen.end());
  }
  return chosen;
}

namespace {

// At most this many faces make a median: more are sampled evenly (a median of
// 1001 of thousands of neutral frames is as good, and the selection is what
// costs).
constexpr std::size_t kMedianFaces = 1001;

// The per-point median of faces aligned (similarity, 68 points) onto the
// first (of at most kMedianFaces of them, evenly spaced: the first, the
// last and those between at equal steps).
LandmarkSet MedianAligned(const std::vector<const LandmarkSet*>& all, const std::string& source) {
  std::vector<const LandmarkSet*> faces = all;
  if (all.size() > kMedianFaces) {
    faces.resize(kMedianFaces);
    for (std::size_t i = 0; i < kMedianFaces; ++i) faces[i] = all[(i * (all.size() - 1) + (kMedianFaces - 1) / 2) / (kMedianFaces - 1)];
  }
  const Eigen::Matrix2Xd& target = faces.front()->points;
  const auto N = static_cast<Eigen::Index>(faces.size()), P = target.cols();
  // Frames down, coordinates across (x0 y0 x1 y1 ...): each coordinate's values over the frames contiguous.
  Eigen::MatrixXd coords(N, 2 * P);
  for (Eigen::Index k = 0; k < N; ++k) {
    const Eigen::Matrix2Xd& f = faces[static_cast<std::size_t>(k)]->points;
    const Similarity s = FitSimilarity(f, target);
    const Eigen::Matrix2Xd a = (s.linear * f).colwise() + s.translation;
    coords.row(k) = Eigen::Map<const Eigen::RowVectorXd>(a.data(), 2 * P);
  }
  LandmarkSet out;
  out.points.resize(2, P);
  out.source = source;
  const auto m = static_cast<std::ptrdiff_t>(N / 2);
  for (Eigen::Index j = 0; j < 2 * P; ++j) {
    double* v = coords.col(j).data();
    std::nth_element(v, v + m, v + N);
    const double upper = v[m];
    // an even count: the mean of the two middle values (the lower one is the largest of the lower half)
    out.points(j % 2, j / 2) = N % 2 ? upper : 0.5 * (*std::max_element(v, v + m) + upper);
  }
  return out;
}

// A stream's neutral is made of at most its last this many chosen frames.
constexpr std::size_t kStreamWindow = 256;


class First final : public NeutralEstimator {
 public:
  First(std::vector<std::size_t> faces, std::size_t k) : faces_(std::move(faces)) { faces_.resize(std::min(faces_.size(), k)); }
  std::vector<std::size_t> Offline() const override { return faces_; }
  std::vector<std::size_t> Add(std::size_t k) override {
    if (chosen_.size() < faces_.size()) chosen_.push_back(k);
    return chosen_;
  }

 private:
  std::vector<std::size_t> faces_, chosen_;
};

class MostNeutral final : public NeutralEstimator {
 public:
  explicit MostNeutral(std::vector<double> p) : p_(std::move(p)) {}
  std::vector<std::size_t> Offline() const override { return NeutralFrames(p_); }
  std::vector<std::size_t> Add(std::size_t k) override {
    if (!first_) first_ = k;
    if (k < p_.size() && !std::isnan(p_[k])) {
      if (p_[k] >= 0.5) likely_.push_back(k);
      if (!best_ || p_[k] > p_[*best_]) best_ = k;
    }
    if (!likely_.empty()) return likely_;
    return {best_ ? *best_ : *first_};
  }

 private:
  std::vector<double> p_;
  std::vector<std::size_t> likely_;
  std::optional<std::size_t> best_, first_;
};

}  // namespace

std::unique_ptr<NeutralEstimator> FirstFrames(std::vector<std::size_t> faces, std::size_t k) { return std::make_unique<First>(std::move(faces), k); }

std::unique_ptr<NeutralEstimator> MostNeutralFrames(std::vector<double> p_neutral) { return std::make_unique<MostNeutral>(std::move(p_neutral)); }

Neutrals FixedNeutral(LandmarkSet face) {
  Neutrals n;
  n.faces.push_back(std::move(face));
  n.made_of.emplace_back();
  return n;
}

Neutrals EstimateNeutrals(const Sequence& seq, NeutralEstimator& estimator, bool incremental) {
  std::vector<std::size_t> faces;
  for (std::size_t k = 0; k < seq.frames.size(); ++k) {
    if (seq.frames[k].has_face()) faces.push_back(k);
  }
  if (faces.empty()) throw std::invalid_argument("EstimateNeutrals: the sequence has no frame with a face");
  const auto median_of = [&](const std::vector<std::size_t>& chosen) {
    std::vector<const LandmarkSet*> sets;
    for (std::size_t k : chosen) sets.push_back(&seq.frames[k].landmarks);
    return MedianAligned(sets, seq.source + " (neutral)");
  };
  Neutrals n;
  if (!incremental) {
    n.made_of.push_back(estimator.Offline());
    n.faces.push_back(median_of(n.made_of[0]));
    return n;
  }
  n.of_frame.assign(seq.frames.size(), 0);
  std::size_t last_size = 0, last_back = 0, size_at_estimate = 0;
  for (std::size_t j = 0; j < faces.size(); ++j) {
    const std::vector<std::size_t> chosen = estimator.Add(faces[j]);
    const bool changed = chosen.size() != last_size || chosen.back() != last_back;
    last_size = chosen.size();
    last_back = chosen.back();
    const std::size_t grown = chosen.size() - std::min(chosen.size(), size_at_estimate);
    if (n.faces.empty() || (changed && (chosen.size() <= 16 || 8 * grown >= std::min(chosen.size(), kStreamWindow)))) {
      std::vector<std::size_t> window(chosen.end() - static_cast<std::ptrdiff_t>(std::min(chosen.size(), kStreamWindow)), chosen.end());
      n.faces.push_back(median_of(window));
      n.made_of.push_back(std::move(window));
      size_at_estimate = chosen.size();
    }
    // this face's frame and the faceless frames after it, up to the next face
    const std::size_t end = j + 1 < faces.size() ? faces[j + 1] : seq.frames.size();
    for (std::size_t k = faces[j]; k < end; ++k) n.of_frame[k] = n.faces.size() - 1;
  }
  return n;
}

}  // namespace fapbayes

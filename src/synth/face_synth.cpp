#include "synth/face_synth.hpp"

#include <cmath>

#include <Eigen/LU>

#include "mpeg4/ibug68.hpp"

namespace fapbayes {

namespace {
Eigen::Vector2d Mean(const Eigen::Matrix2Xd& p, const std::vector<int>& idx) {
  Eigen::Vector2d m = Eigen::Vector2d::Zero();
  for (int i : idx) m += p.col(i);
  return m / static_cast<double>(idx.size());
}

Eigen::Matrix2d Rotation(double angle) {
  Eigen::Matrix2d r;
  r << std::cos(angle), -std::sin(angle), std::sin(angle), std::cos(angle);
  return r;
}
}  // namespace

LandmarkSet SynthesizeNeutral(const NeutralFace& face, const FaceOptions& options, Random& rng) {
  // Identity variation: from the face's principal modes when it has them
  // (mean + sum_k b_k sqrt(variance_k) mode_k), else each coordinate drawn
  // from its mean and sd independently; a draw whose FAP units fall below
  // half those of the mean face (lids or lips crossing, which no real
  // neutral face shows) is drawn again.
  const auto distances = [](const Eigen::Matrix2Xd& points) {
    LandmarkSet s;
    s.points = points;
    return NeutralDistances(ToFeaturePoints(s));
  };
  const auto mean_distances = distances(face.mean);
  Eigen::Matrix2Xd p = face.mean;
  for (int attempt = 0; options.identity && attempt < 1000; ++attempt) {
    p = face.mean;
    if (face.modes.cols() > 0) {
      Eigen::VectorXd b(face.modes.cols());
      for (Eigen::Index k = 0; k < b.size(); ++k) b[k] = rng.Normal() * std::sqrt(face.mode_variance[k]);
      const Eigen::VectorXd offset = face.modes * b;  // x0, y0, x1, y1, ...: the column-major layout of a 2 x 68 matrix
      p += Eigen::Map<const Eigen::Matrix2Xd>(offset.data(), 2, p.cols());
    } else {
      for (Eigen::Index j = 0; j < p.cols(); ++j) {
        p(0, j) += face.sd(0, j) * rng.Normal();
        p(1, j) += face.sd(1, j) * rng.Normal();
      }
    }
    const auto d = distances(p);
    bool plausible = true;
    for (std::size_t u = 0; u < d.size(); ++u) plausible = plausible && d[u] >= 0.5 * mean_distances[u];
    if (plausible) break;
    p = face.mean;
  }
  const Eigen::Vector2d left = Mean(p, FindIbugFpSource({3, 5})->points), right = Mean(p, FindIbugFpSource({3, 6})->points);
  const double es = (left - right).norm();
  const double scale = options.face_size / 2.3 / es;
  const Eigen::Vector2d c = (left + right) / 2.0;
  LandmarkSet set;
  set.points = ((p.colwise() - c) * scale).colwise() + options.centre;
  set.source = "synthetic";
  return set;
}

LandmarkSet ApplyFaps(const LandmarkSet& neutral, const std::vector<int>& faps, const Eigen::VectorXd& values) {
  return ApplyFapsInFrame(neutral, neutral, faps, values);
}

LandmarkSet ApplyFapsInFrame(const LandmarkSet& face, const LandmarkSet& frame, const std::vector<int>& faps, const Eigen::VectorXd& values) {
  const FeaturePoints n = ToFeaturePoints(frame);
  const Eigen::Vector2d v = n.At({3, 5}) - n.At({3, 6});
  // Head frame -> image: the inverse of the measurement's de-roll.
  const Eigen::Matrix2d to_image = Rotation(std::atan2(v.y(), v.x()));
  FeaturePoints level = n;
  const Eigen::Vector2d c = (n.At({3, 5}) + n.At({3, 6})) / 2.0;
  for (int s = 0; s < FeaturePoints::kSlots; ++s) {
    if (level.HasSlot(s)) level.AtSlot(s) = c + to_image.transpose() * (level.AtSlot(s) - c);
  }
  const auto radius = [&] {
    const Eigen::Vector2d m = frame.points.rowwise().mean();
    return std::sqrt((frame.points.colwise() - m).squaredNorm() / static_cast<double>(frame.points.cols()));
  }();
  const Fapu fapu = FapuFromNeutral(level, radius, frame.source);
  Eigen::Matrix2Xd p = face.points;
  for (std::size_t k = 0; k < faps.size(); ++k) {
    if (faps[k] < 1 || faps[k] > kNumFaps) continue;
    const FapInfo& fap = Fap(faps[k]);
    const auto axis = ImageAxisOf(fap);
    const FpSource* source = FindIbugFpSource(fap.fp);
    if (!axis || !source) continue;
    Eigen::Vector2d head = Eigen::Vector2d::Zero();
    head[axis->axis] = axis->sign * values[static_cast<Eigen::Index>(k)] * fapu.Get(fap.unit);
    const Eigen::Vector2d d = to_image * head;
    for (int i : source->points) p.col(i) += d;
  }
  LandmarkSet out = face;
  out.points = p;
  return out;
}

LandmarkSet FaceAgainstMeanFace(const LandmarkSet& identity, const LandmarkSet& mean_face, const std::vector<int>& faps, const Eigen::VectorXd& values,
                                const MeasureOptions& measurement) {
  // The similarity T that the measurement fits from the identity's stable
  // points onto the mean face's; the mean face seen in the identity's
  // coordinates is T^-1 (mean face). The FAPs the identity itself has
  // against the mean face are taken off, so that the result measures `values`.
  const auto& stable = IbugStablePoints();
  Eigen::Matrix2Xd from(2, static_cast<Eigen::Index>(stable.size())), to(2, static_cast<Eigen::Index>(stable.size()));
  for (std::size_t k = 0; k < stable.size(); ++k) {
    from.col(static_cast<Eigen::Index>(k)) = identity.points.col(stable[k]);
    to.col(static_cast<Eigen::Index>(k)) = mean_face.points.col(stable[k]);
  }
  const Similarity t = FitSimilarity(from, to);
  const Eigen::Matrix2d inverse = t.linear.inverse();
  LandmarkSet frame = mean_face;
  frame.points = inverse * (mean_face.points.colwise() - t.translation);
  MeasureOptions options = measurement;
  options.faps = faps;
  const Eigen::VectorXd own = MeasureFaps(mean_face, identity, options, identity.source).values;
  Eigen::VectorXd delta = values - own;
  for (Eigen::Index k = 0; k < delta.size(); ++k) {
    if (std::isnan(delta[k])) delta[k] = 0;
  }
  return ApplyFapsInFrame(identity, frame, faps, delta);
}

LandmarkSet RandomPose(const LandmarkSet& set, Random& rng, double max_degrees, double max_scale, double max_shift) {
  const double angle = rng.Uniform(-max_degrees, max_degrees) * M_PI / 180.0;
  const double scale = std::exp(rng.Uniform(-std::log(max_scale), std::log(max_scale)));
  const Eigen::Vector2d shift(rng.Uniform(-max_shift, max_shift), rng.Uniform(-max_shift, max_shift));
  const Eigen::Vector2d c = set.points.rowwise().mean();
  LandmarkSet out = set;
  out.points = ((scale * Rotation(angle)) * (set.points.colwise() - c)).colwise() + (c + shift);
  return out;
}

LandmarkSet AddNoise(const LandmarkSet& set, double sd, Random& rng) {
  LandmarkSet out = set;
  if (sd <= 0) return out;
  for (Eigen::Index j = 0; j < out.points.cols(); ++j) {
    out.points(0, j) += rng.Normal(0.0, sd);
    out.points(1, j) += rng.Normal(0.0, sd);
  }
  return out;
}

}  // namespace fapbayes

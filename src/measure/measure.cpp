#include "measure/measure.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>


#include "core/error.hpp"
#include "mpeg4/ibug68.hpp"

namespace fapbayes {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr FpId kLeftEye{3, 5}, kRightEye{3, 6};
// A unit's X0 must be at least this fraction of the face size (see header).
constexpr double kMinUnitFraction = 0.02;

double RmsRadius(const Eigen::Matrix2Xd& points) {
  if (points.cols() == 0) return 0.0;
  const Eigen::Vector2d c = points.rowwise().mean();
  return std::sqrt((points.colwise() - c).squaredNorm() / static_cast<double>(points.cols()));
}

double MaxAbs(const Eigen::Matrix2Xd& points) {
  double m = 0.0;
  for (Eigen::Index j = 0; j < points.cols(); ++j) m = std::max({m, std::abs(points(0, j)), std::abs(points(1, j))});
  return m;
}

void ApplyToAll(const Similarity& t, FeaturePoints& fps) {
  for (int s = 0; s < FeaturePoints::kSlots; ++s) {
    if (fps.HasSlot(s)) fps.AtSlot(s) = t.Apply(fps.AtSlot(s));
  }
}

}  // namespace

std::array<double, kNumLengthUnits> NeutralDistances(const FeaturePoints& n) {
  auto y = [&](int g, int i) { return n.Has({g, i}) ? n.At({g, i}).y() : kNaN; };
  auto x = [&](int g, int i) { return n.Has({g, i}) ? n.At({g, i}).x() : kNaN; };
  std::array<double, kNumLengthUnits> d{};
  d[static_cast<int>(FapUnit::kES)] = x(3, 5) - x(3, 6);
  d[static_cast<int>(FapUnit::kIRISD)] = ((y(3, 3) - y(3, 1)) + (y(3, 4) - y(3, 2))) / 2.0;
  d[static_cast<int>(FapUnit::kENS)] = y(9, 15) - (y(3, 5) + y(3, 6)) / 2.0;
  d[static_cast<int>(FapUnit::kMNS)] = y(2, 2) - y(9, 15);
  d[static_cast<int>(FapUnit::kMW)] = x(8, 3) - x(8, 4);
  return d;
}

Similarity FitSimilarity(const Eigen::Matrix2Xd& from, const Eigen::Matrix2Xd& to) {
  if (from.cols() != to.cols() || from.cols() < 2) {
    throw std::invalid_argument("FitSimilarity: needs two 2 x n matrices with n >= 2, got n = " + std::to_string(from.cols()) +
                                " and " + std::to_string(to.cols()));
  }
  // Umeyama's least-squares similarity in closed form for 2-D: with centred
  // points a (from) and b (to), the rotation angle is atan2(sum a x b,
  // sum a . b) and the scale |(sum a . b, sum a x b)| / sum |a|^2. A rotation
  // angle, never a reflection, by construction.
  const Eigen::Vector2d mean_from = from.rowwise().mean();
  const Eigen::Vector2d mean_to = to.rowwise().mean();
  double dot = 0.0, cross = 0.0, norm = 0.0;
  for (Eigen::Index j = 0; j < from.cols(); ++j) {
    const Eigen::Vector2d a = from.col(j) - mean_from;
    const Eigen::Vector2d b = to.col(j) - mean_to;
    dot += a.dot(b);
    cross += a.x() * b.y() - a.y() * b.x();
    norm += a.squaredNorm();
  }
  if (!(norm > 0.0)) throw std::invalid_argument("FitSimilarity: the points to map all coincide");
  Similarity t;
  t.linear << dot, -cross, cross, dot;
  t.linear /= norm;
  t.translation = mean_to - t.linear * mean_from;
  return t;
}

Fapu FapuFromNeutral(const FeaturePoints& neutral, double face_size, const std::string& where) {
  static constexpr std::array<FapUnit, kNumLengthUnits> kUnits = {FapUnit::kES, FapUnit::kIRISD, FapUnit::kENS, FapUnit::kMNS,
                                                                  FapUnit::kMW};
  const auto x0 = NeutralDistances(neutral);
  Fapu fapu;
  for (FapUnit u : kUnits) {
    const double d = x0[static_cast<std::size_t>(u)];
    if (std::isnan(d)) {
      fapu.unit[static_cast<std::size_t>(u)] = kNaN;
      continue;
    }
    if (!(d >= kMinUnitFraction * face_size) || !(face_size > 0)) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "degenerate neutral face: %s0 = %.4g px, expected a clearly positive distance (at least %.3g px)",
                    std::string(Name(u)).c_str(), d, kMinUnitFraction * face_size);
      throw InputError(where, buf);
    }
    fapu.unit[static_cast<std::size_t>(u)] = d / 1024.0;
  }
  return fapu;
}

MeasureOptions MeasureOptionsByName(const std::string& name) {
  MeasureOptions options;
  options.name = name;
  if (name == "ckplus-reference") return options;
  if (name == "no-rigid") {
    options.remove_rigid = false;
    return options;
  }
  if (name == "raw") {
    options.remove_rigid = false;
    options.deroll = false;
    return options;
  }
  throw UsageError("unknown measurement \"" + name + "\": expected ckplus-reference, no-rigid or raw");
}

PreparedNeutral::PreparedNeutral(const LandmarkSet& neutral, const MeasureOptions& options)
    : options_(options), source_(neutral.source), is68_(neutral.scheme == LandmarkScheme::kIbug68), raw_(ToFeaturePoints(neutral)) {
  if (options_.remove_rigid && is68_) {
    const auto& idx = IbugStablePoints();
    stable_.resize(2, static_cast<Eigen::Index>(idx.size()));
    for (std::size_t k = 0; k < idx.size(); ++k) stable_.col(static_cast<Eigen::Index>(k)) = neutral.points.col(idx[k]);
  }
  eyes_ = raw_.Has(kLeftEye) && raw_.Has(kRightEye);
  derolled_ = raw_;
  if (!eyes_) return;  // Measure fails (after the checks that come first)
  if (options_.deroll) {
    const Eigen::Vector2d c = (raw_.At(kLeftEye) + raw_.At(kRightEye)) / 2.0;
    const Eigen::Vector2d v = raw_.At(kLeftEye) - raw_.At(kRightEye);
    const double angle = -std::atan2(v.y(), v.x());
    Eigen::Matrix2d r;
    r << std::cos(angle), -std::sin(angle), std::sin(angle), std::cos(angle);
    deroll_ = Similarity{r, c - r * c};
    ApplyToAll(deroll_, derolled_);
  }
  try {
    fapu_ = FapuFromNeutral(derolled_, RmsRadius(neutral.points), neutral.source);
  } catch (const InputError& e) {
    fapu_error_ = {e.where(), e.message()};
    return;
  }
  // Per measured FAP: the FP's slot, its axis and sign, the unit, and the neutral's coordinate.
  for (int number : options_.faps) {
    const FapInfo& fap = Fap(number);
    const auto axis = ImageAxisOf(fap);
    Column c;
    if (axis && derolled_.Has(fap.fp)) {
      c.slot = FeaturePoints::Slot(fap.fp);
      c.axis = axis->axis;
      c.sign = axis->sign;
      c.unit = fapu_.Get(fap.unit);
      c.neutral = derolled_.At(fap.fp)[axis->axis];
    }
    columns_.push_back(c);
  }
}

FapMeasurement PreparedNeutral::Measure(const LandmarkSet& expressive, const std::string& sample) const {
  const auto prefix = [&] { return sample.empty() ? std::string() : "sample " + sample + ": "; };
  const auto fail = [&](const std::string& source, const std::string& message) { throw InputError(source, prefix() + message); };
  FeaturePoints e = ToFeaturePoints(expressive);

  if (options_.remove_rigid) {
    Eigen::Matrix2Xd from, to;
    if (is68_ && expressive.scheme == LandmarkScheme::kIbug68) {
      const auto& idx = IbugStablePoints();
      from.resize(2, static_cast<Eigen::Index>(idx.size()));
      for (std::size_t k = 0; k < idx.size(); ++k) from.col(static_cast<Eigen::Index>(k)) = expressive.points.col(idx[k]);
      to = stable_;
    } else {
      std::vector<FpId> common;
      for (FpId fp : StableFps()) {
        if (raw_.Has(fp) && e.Has(fp)) common.push_back(fp);
      }
      if (common.size() < 2) {
        fail(expressive.source, "cannot remove the head motion: expected at least 2 of the stable FPs 9.3, 3.12, 3.8, 3.11, 3.7 in both frames, found " +
                                    std::to_string(common.size()));
      }
      from.resize(2, static_cast<Eigen::Index>(common.size()));
      to.resize(2, static_cast<Eigen::Index>(common.size()));
      for (std::size_t k = 0; k < common.size(); ++k) {
        from.col(static_cast<Eigen::Index>(k)) = e.At(common[k]);
        to.col(static_cast<Eigen::Index>(k)) = raw_.At(common[k]);
      }
    }
    if (!(RmsRadius(to) > 1e-9 * (1.0 + MaxAbs(to)))) fail(source_, "cannot remove the head motion: the stable points all coincide");
    if (!(RmsRadius(from) > 1e-9 * (1.0 + MaxAbs(from)))) fail(expressive.source, "cannot remove the head motion: the stable points all coincide");
    ApplyToAll(FitSimilarity(from, to), e);
  }

  if (!eyes_) fail(source_, "expected the eye centres (FPs 3.5 and 3.6), found them missing");
  if (!e.Has(kLeftEye) || !e.Has(kRightEye)) fail(expressive.source, "expected the eye centres (FPs 3.5 and 3.6), found them missing");
  if (options_.deroll) ApplyToAll(deroll_, e);
  if (fapu_error_) throw InputError(fapu_error_->first, prefix() + fapu_error_->second);

  FapMeasurement out;
  out.fapu = fapu_;
  out.values.resize(static_cast<Eigen::Index>(columns_.size()));
  for (std::size_t k = 0; k < columns_.size(); ++k) {
    const Column& c = columns_[k];
    double value = kNaN;
    if (c.slot >= 0 && e.HasSlot(c.slot)) {
      const double delta = e.AtSlot(c.slot)[c.axis] - c.neutral;
      value = c.sign * delta / c.unit;  // NaN when the unit is unavailable
    }
    out.values[static_cast<Eigen::Index>(k)] = value;
  }
  return out;
}

FapMeasurement MeasureFaps(const LandmarkSet& neutral, const LandmarkSet& expressive, const MeasureOptions& options,
                           const std::string& sample) {
  return PreparedNeutral(neutral, options).Measure(expressive, sample);
}

}  // namespace fapbayes

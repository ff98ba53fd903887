#include "landmarks/landmark_set.hpp"

#include <stdexcept>

#include "mpeg4/ibug68.hpp"

namespace fapbayes {

namespace {
// First slot of each group 0..11; groups 2..11 hold 14,14,6,4,4,1,10,15,10,6 FPs.
constexpr std::array<int, 12> kGroupOffset = {0, 0, 0, 14, 28, 34, 38, 42, 43, 53, 68, 78};
}  // namespace

int FeaturePoints::Slot(FpId fp) {
  if (!IsDefinedFp(fp)) return -1;
  return kGroupOffset[static_cast<std::size_t>(fp.group)] + fp.index - 1;
}

FpId FeaturePoints::FpOfSlot(int slot) {
  for (int g = 11; g >= 2; --g) {
    if (slot >= kGroupOffset[static_cast<std::size_t>(g)]) return FpId{g, slot - kGroupOffset[static_cast<std::size_t>(g)] + 1};
  }
  return FpId{};
}

bool FeaturePoints::Has(FpId fp) const {
  const int slot = Slot(fp);
  return slot >= 0 && has_[static_cast<std::size_t>(slot)];
}

const Eigen::Vector2d& FeaturePoints::At(FpId fp) const {
  const int slot = Slot(fp);
  if (slot < 0 || !has_[static_cast<std::size_t>(slot)]) throw std::out_of_range("FeaturePoints::At: no feature point " + ToString(fp));
  return points_[static_cast<std::size_t>(slot)];
}

void FeaturePoints::Set(FpId fp, const Eigen::Vector2d& p) {
  const int slot = Slot(fp);
  if (slot < 0) throw std::out_of_range("FeaturePoints::Set: " + ToString(fp) + " is not an MPEG-4 feature point");
  points_[static_cast<std::size_t>(slot)] = p;
  has_.set(static_cast<std::size_t>(slot));
}

FeaturePoints ToFeaturePoints(const LandmarkSet& set) {
  FeaturePoints out;
  if (set.scheme == LandmarkScheme::kMpeg4Fp) {
    for (int j = 0; j < set.size(); ++j) out.Set(set.fps[static_cast<std::size_t>(j)], set.points.col(j));
    return out;
  }
  // The mapping table with each FP's slot looked up once (this runs for every frame of a sequence).
  struct SlotSource {
    int slot;
    std::vector<int> points;
    double count;
  };
  static const std::vector<SlotSource> table = [] {
    std::vector<SlotSource> t;
    for (const auto& source : IbugFpSources()) t.push_back({FeaturePoints::Slot(source.fp), source.points, static_cast<double>(source.points.size())});
    return t;
  }();
  for (const SlotSource& source : table) {
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    for (int i : source.points) sum += set.points.col(i);
    out.SetSlot(source.slot, sum / source.count);
  }
  return out;
}

}  // namespace fapbayes

// Landmark sets: the 2-D points of one face in one image.
//
// Units and conventions: pixels, image coordinates, x grows to the right of
// the image, y grows downwards. A set is either the 68 points of the
// iBUG/300-W/dlib scheme (0-based iBUG order) or a set of MPEG-4 feature
// points labelled directly (one column per FP named in `fps`).
#pragma once

#include <array>
#include <bitset>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "mpeg4/faps.hpp"

namespace fapbayes {

enum class LandmarkScheme { kIbug68, kMpeg4Fp };

// A face box as a detector or annotation tool gives it (pixels).
struct FaceBox {
  double left = 0, top = 0, width = 0, height = 0;
  std::optional<double> score;  // detector score, when known
};

struct LandmarkSet {
  LandmarkScheme scheme = LandmarkScheme::kIbug68;
  Eigen::Matrix2Xd points;  // column j = (x, y) of point j
  std::vector<FpId> fps;    // kMpeg4Fp only: the FP of each column
  std::string source;       // where it came from: "file", "file:line" or "file#k"
  std::optional<FaceBox> box;
  std::string image;        // the image the points were placed on, when known

  int size() const { return static_cast<int>(points.cols()); }
};

// The MPEG-4 feature points of a face, dense over all 84 defined FPs.
class FeaturePoints {
 public:
  static constexpr int kSlots = 84;
  // Slot of a defined FP (see IsDefinedFp), -1 otherwise.
  static int Slot(FpId fp);
  static FpId FpOfSlot(int slot);

  bool Has(FpId fp) const;
  const Eigen::Vector2d& At(FpId fp) const;  // requires Has(fp)
  void Set(FpId fp, const Eigen::Vector2d& p);
  void SetSlot(int slot, const Eigen::Vector2d& p) {  // requires 0 <= slot < kSlots
    points_[static_cast<std::size_t>(slot)] = p;
    has_.set(static_cast<std::size_t>(slot));
  }
  bool HasSlot(int slot) const { return has_[static_cast<std::size_t>(slot)]; }
  Eigen::Vector2d& AtSlot(int slot) { return points_[static_cast<std::size_t>(slot)]; }
  const Eigen::Vector2d& AtSlot(int slot) const { return points_[static_cast<std::size_t>(slot)]; }

 private:
  std::array<Eigen::Vector2d, kSlots> points_;
  std::bitset<kSlots> has_;
};

// The FPs of a set: from the 68-point mapping table, or as labelled.
FeaturePoints ToFeaturePoints(const LandmarkSet& set);

}  // namespace fapbayes

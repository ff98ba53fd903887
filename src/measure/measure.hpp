// FAP measurement: from a neutral and an expressive landmark set of the same
// person to FAP values, exactly as ../shared/reference/fap-measurement.md
// specifies (the measurement the shipped statistics were made with).
//
//  1. FPs from the 68 points (mpeg4/ibug68.hpp), or as labelled.
//  2. Rigid head motion removed: a similarity transform (uniform scale,
//     rotation, translation, no reflection; Umeyama) fitted on the stable
//     points maps the expressive frame onto the neutral one. Stable points:
//     iBUG 0, 16, 27, 30, 36, 39, 42, 45; for FP-labelled input, the stable
//     FPs 9.3, 3.12, 3.8, 3.11, 3.7 present in both frames (at least 2).
//  3. De-roll: both frames rotated about the midpoint c of the neutral 3.5
//     and 3.6 so that the neutral vector 3.6 -> 3.5 points along +x.
//  4. FAPU from the neutral frame (FapuFromNeutral).
//  5. FAP = s * (p_expressive - p_neutral)[axis] / unit, axis and s from the
//     FAP's positive direction (mpeg4/faps.hpp, ImageAxisOf).
//
// Units: landmarks in pixels (x right, y down, subject's left = +x); FAP
// values in FAPU counts. A FAP whose FP or unit is not available (an FP file
// without that point) is NaN: reported unavailable, never guessed.
#pragma once

#include <optional>
#include <utility>

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "landmarks/landmark_set.hpp"
#include "mpeg4/faps.hpp"

namespace fapbayes {

// FAP units of a neutral face, in pixels per FAPU count (X0 / 1024), for the
// five length units; NaN when the FPs that define a unit are missing.
struct Fapu {
  std::array<double, kNumLengthUnits> unit{};  // indexed by FapUnit (ES..MW)
  double Get(FapUnit u) const { return unit[static_cast<std::size_t>(u)]; }
};

// X0 of each length unit (fap-measurement.md section 4) in pixels, indexed
// by FapUnit; NaN where an FP is missing. Requires a de-rolled frame.
std::array<double, kNumLengthUnits> NeutralDistances(const FeaturePoints& neutral);

// Measures the FAPU on a neutral, de-rolled frame. Each X0 must be clearly
// positive: at least 2% of the face's size (the RMS distance of the neutral
// points from their centroid, `face_size`); otherwise InputError naming
// `where` (the neutral file) and the unit (closed eyes, points in the wrong
// order, ...).
Fapu FapuFromNeutral(const FeaturePoints& neutral, double face_size, const std::string& where);

// Variants of the measurement; each has its own name, recorded in models.
struct MeasureOptions {
  std::string name = "ckplus-reference";  // the default: fap-measurement.md, exactly
  bool remove_rigid = true;               // step 2
  bool deroll = true;                     // step 3
  std::vector<int> faps = Table1Faps();   // which FAPs to measure, in output order
};
// Named variants: "ckplus-reference" (default), "no-rigid" (skip step 2),
// "raw" (skip steps 2 and 3). Throws UsageError for other names.
MeasureOptions MeasureOptionsByName(const std::string& name);

struct FapMeasurement {
  Eigen::VectorXd values;  // one per MeasureOptions::faps; NaN = unavailable
  Fapu fapu;
};

// Requires: both sets of the same face. Throws InputError, naming the
// frame's file (LandmarkSet::source) and the sample id `sample`, when the FPs needed for alignment, de-roll or a unit are
// missing or degenerate.
FapMeasurement MeasureFaps(const LandmarkSet& neutral, const LandmarkSet& expressive, const MeasureOptions& options,
                           const std::string& sample);

// The similarity transform (2x2 linear part = scale * rotation, and a
// translation) that best maps `from` onto `to` in least squares, without
// reflection (Umeyama 1991). Both 2 x n, n >= 2, points not all equal.
struct Similarity {
  Eigen::Matrix2d linear = Eigen::Matrix2d::Identity();
  Eigen::Vector2d translation = Eigen::Vector2d::Zero();
  Eigen::Vector2d Apply(const Eigen::Vector2d& p) const { return linear * p + translation; }
};
Similarity FitSimilarity(const Eigen::Matrix2Xd& from, const Eigen::Matrix2Xd& to);

// The neutral half of MeasureFaps, done once for many expressive frames of
// one face (a sequence against its neutral): the neutral's FPs, stable
// points, de-roll and FAPU. Measure(e, sample) gives exactly
// MeasureFaps(neutral, e, options, sample), the same values and the same
// errors in the same order (a bad neutral fails at Measure, where
// MeasureFaps fails). Immutable: Measure may run on several threads.
class PreparedNeutral {
 public:
  PreparedNeutral(const LandmarkSet& neutral, const MeasureOptions& options);
  FapMeasurement Measure(const LandmarkSet& expressive, const std::string& sample) const;

 private:
  MeasureOptions options_;
  std::string source_;
  bool is68_ = false, eyes_ = false;
  FeaturePoints raw_, derolled_;
  Eigen::Matrix2Xd stable_;
  Similarity deroll_;
  Fapu fapu_;
  std::optional<std::pair<std::string, std::string>> fapu_error_;  // where, message
  struct Column {
    int slot = -1;  // -1: not measurable (no image axis, or the neutral lacks the FP)
    int axis = 0, sign = 1;
    double unit = 0, neutral = 0;
  };
  std::vector<Column> columns_;  // one per options_.faps
};

}  // namespace fapbayes

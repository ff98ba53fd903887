// The 68 MPEG-4 Facial Animation Parameters, the FAP units and the
// feature-point (FP) numbering: one table, read by every stage (measurement,
// model, classifier, synthesis, .fap files).
//
// Conventions. "Left" and "right" are the subject's own. In MPEG-4's frame
// +X points to the subject's left and +Y up; in image coordinates (x right,
// y down, unmirrored camera) that is: left = +x, right = -x, up = -y,
// down = +y. A FAP value is a count of FAP units (FAPU): displacement in
// pixels = value * unit, unit = X0 / 1024 measured on the neutral face
// (AU = 1e-5 rad, not divided). Source: ../shared/reference/mpeg4-facts.md
// sections 0-2 (vAcademia's MPEG4FAPS table, cross-checked with Xface).
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace fapbayes {

enum class FapUnit { kES, kIRISD, kENS, kMNS, kMW, kAU, kNone };
inline constexpr int kNumLengthUnits = 5;  // ES, IRISD, ENS, MNS, MW: the ones measured on a face
std::string_view Name(FapUnit u);          // "ES", "IRISD", ... "AU", "-"

// Positive direction of a FAP, in MPEG-4 terms.
enum class FapDirection { kLeft, kRight, kUp, kDown, kForward, kGrowing, kConcaveUp, kNone };

// An MPEG-4 feature point, e.g. 3.5 (group 3, index 5). group == 0: none.
struct FpId {
  int group = 0;
  int index = 0;
  bool valid() const { return group > 0; }
  friend bool operator==(FpId a, FpId b) { return a.group == b.group && a.index == b.index; }
  friend bool operator!=(FpId a, FpId b) { return !(a == b); }
  friend bool operator<(FpId a, FpId b) { return a.group != b.group ? a.group < b.group : a.index < b.index; }
};
std::string ToString(FpId fp);  // "3.5"
// The FPs that MPEG-4 defines (84: groups 2-11 with their sizes).
bool IsDefinedFp(FpId fp);

struct FapInfo {
  int number;             // 1..68
  std::string_view name;  // e.g. "raise_l_i_eyebrow"
  FapUnit unit;
  bool unidirectional;    // only 3, 14, 41, 42, 47
  FapDirection direction;
  FpId fp;                // the FP it moves (invalid for FAPs 1, 2)
};

inline constexpr int kNumFaps = 68;
// Index i holds FAP i + 1.
const std::array<FapInfo, kNumFaps>& Faps();
// Throws std::out_of_range for numbers outside 1..68.
const FapInfo& Fap(int number);

// The FAP's displacement axis and sign in image coordinates, for FAPs that
// move an FP in the image plane (left/right/up/down): value * unit =
// sign * displacement[axis], axis 0 = x, 1 = y.
struct ImageAxis {
  int axis;
  int sign;
};
std::optional<ImageAxis> ImageAxisOf(const FapInfo& fap);

// The 33 low-level FAPs that the paper's Table 1 names, in FAP order: the
// default measured set (../shared/reference/fap-measurement.md section 5).
const std::vector<int>& Table1Faps();

// Column name in FAP tables: "f<number>_<name>", e.g. "f31_raise_l_i_eyebrow".
std::string FapColumnName(int number);
// Parses a column name back (the name part must match the table); nullopt otherwise.
std::optional<int> ParseFapColumnName(std::string_view column);

}  // namespace fapbayes

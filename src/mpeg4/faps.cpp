#include "mpeg4/faps.hpp"

#include <stdexcept>

#include "core/text.hpp"

namespace fapbayes {

namespace {
using D = FapDirection;
using U = FapUnit;
constexpr FpId kNoFp{0, 0};

// From ../shared/reference/mpeg4-facts.md section 1. Parenthesised FPs of
// the eye and head rotations (vAcademia) are kept: they are informative only,
// these FAPs are not measured from 2-D points.
const std::array<FapInfo, kNumFaps> kFaps = {{
    {1, "viseme", U::kNone, false, D::kNone, kNoFp},
    {2, "expression", U::kNone, false, D::kNone, kNoFp},
    {3, "open_jaw", U::kMNS, true, D::kDown, {2, 1}},
    {4, "lower_t_midlip", U::kMNS, false, D::kDown, {2, 2}},
    {5, "raise_b_midlip", U::kMNS, false, D::kUp, {2, 3}},
    {6, "stretch_l_cornerlip", U::kMW, false, D::kLeft, {2, 4}},
    {7, "stretch_r_cornerlip", U::kMW, false, D::kRight, {2, 5}},
    {8, "lower_t_lip_lm", U::kMNS, false, D::kDown, {2, 6}},
    {9, "lower_t_lip_rm", U::kMNS, false, D::kDown, {2, 7}},
    {10, "raise_b_lip_lm", U::kMNS, false, D::kUp, {2, 8}},
    {11, "raise_b_lip_rm", U::kMNS, false, D::kUp, {2, 9}},
    {12, "raise_l_cornerlip", U::kMNS, false, D::kUp, {2, 4}},
    {13, "raise_r_cornerlip", U::kMNS, false, D::kUp, {2, 5}},
    {14, "thrust_jaw", U::kMNS, true, D::kForward, {2, 1}},
    {15, "shift_jaw", U::kMW, false, D::kRight, {2, 1}},
    {16, "push_b_lip", U::kMNS, false, D::kForward, {2, 3}},
    {17, "push_t_lip", U::kMNS, false, D::kForward, {2, 2}},
    {18, "depress_chin", U::kMNS, false, D::kUp, {2, 10}},
    {19, "close_t_l_eyelid", U::kIRISD, false, D::kDown, {3, 1}},
    {20, "close_t_r_eyelid", U::kIRISD, false, D::kDown, {3, 2}},
    {21, "close_b_l_eyelid", U::kIRISD, false, D::kUp, {3, 3}},
    {22, "close_b_r_eyelid", U::kIRISD, false, D::kUp, {3, 4}},
    {23, "yaw_l_eyeball", U::kAU, false, D::kLeft, {3, 5}},
    {24, "yaw_r_eyeball", U::kAU, false, D::kLeft, {3, 6}},
    {25, "pitch_l_eyeball", U::kAU, false, D::kDown, {3, 5}},
    {26, "pitch_r_eyeball", U::kAU, false, D::kDown, {3, 6}},
    {27, "thrust_l_eyeball", U::kES, false, D::kForward, {3, 5}},
    {28, "thrust_r_eyeball", U::kES, false, D::kForward, {3, 6}},
    {29, "dilate_l_pupil", U::kIRISD, false, D::kGrowing, {3, 5}},
    {30, "dilate_r_pupil", U::kIRISD, false, D::kGrowing, {3, 6}},
    {31, "raise_l_i_eyebrow", U::kENS, false, D::kUp, {4, 1}},
    {32, "raise_r_i_eyebrow", U::kENS, false, D::kUp, {4, 2}},
    {33, "raise_l_m_eyebrow", U::kENS, false, D::kUp, {4, 3}},
    {34, "raise_r_m_eyebrow", U::kENS, false, D::kUp, {4, 4}},
    {35, "raise_l_o_eyebrow", U::kENS, false, D::kUp, {4, 5}},
    {36, "raise_r_o_eyebrow", U::kENS, false, D::kUp, {4, 6}},
    {37, "squeeze_l_eyebrow", U::kES, false, D::kRight, {4, 1}},
    {38, "squeeze_r_eyebrow", U::kES, false, D::kLeft, {4, 2}},
    {39, "puff_l_cheek", U::kES, false, D::kLeft, {5, 1}},
    {40, "puff_r_cheek", U::kES, false, D::kRight, {5, 2}},
    {41, "lift_l_cheek", U::kENS, true, D::kUp, {5, 3}},
    {42, "lift_r_cheek", U::kENS, true, D::kUp, {5, 4}},
    {43, "shift_tongue_tip", U::kMW, false, D::kRight, {6, 1}},
    {44, "raise_tongue_tip", U::kMNS, false, D::kUp, {6, 1}},
    {45, "thrust_tongue_tip", U::kMW, false, D::kForward, {6, 1}},
    {46, "raise_tongue", U::kMNS, false, D::kUp, {6, 2}},
    {47, "tongue_roll", U::kAU, true, D::kConcaveUp, {6, 3}},
    {48, "head_pitch", U::kAU, false, D::kDown, {7, 1}},
    {49, "head_yaw", U::kAU, false, D::kLeft, {7, 1}},
    {50, "head_roll", U::kAU, false, D::kRight, {7, 1}},
    {51, "lower_t_midlip_o", U::kMNS, false, D::kDown, {8, 1}},
    {52, "raise_b_midlip_o", U::kMNS, false, D::kUp, {8, 2}},
    {53, "stretch_l_cornerlip_o", U::kMW, false, D::kLeft, {8, 3}},
    {54, "stretch_r_cornerlip_o", U::kMW, false, D::kRight, {8, 4}},
    {55, "lower_t_lip_lm_o", U::kMNS, false, D::kDown, {8, 5}},
    {56, "lower_t_lip_rm_o", U::kMNS, false, D::kDown, {8, 6}},
    {57, "raise_b_lip_lm_o", U::kMNS, false, D::kUp, {8, 7}},
    {58, "raise_b_lip_rm_o", U::kMNS, false, D::kUp, {8, 8}},
    {59, "raise_l_cornerlip_o", U::kMNS, false, D::kUp, {8, 3}},
    {60, "raise_r_cornerlip_o", U::kMNS, false, D::kUp, {8, 4}},
    {61, "stretch_l_nose", U::kENS, false, D::kLeft, {9, 1}},
    {62, "stretch_r_nose", U::kENS, false, D::kRight, {9, 2}},
    {63, "raise_nose", U::kENS, false, D::kUp, {9, 3}},
    {64, "bend_nose", U::kENS, false, D::kRight, {9, 3}},
    {65, "raise_l_ear", U::kENS, false, D::kUp, {10, 1}},
    {66, "raise_r_ear", U::kENS, false, D::kUp, {10, 2}},
    {67, "pull_l_ear", U::kENS, false, D::kLeft, {10, 3}},
    {68, "pull_r_ear", U::kENS, false, D::kRight, {10, 4}},
}};

// FPs per group, groups 2..11 (mpeg4-facts.md section 3): 84 in all.
constexpr std::array<int, 12> kFpsPerGroup = {0, 0, 14, 14, 6, 4, 4, 1, 10, 15, 10, 6};
}  // namespace

std::string_view Name(FapUnit u) {
  switch (u) {
    case U::kES: return "ES";
    case U::kIRISD: return "IRISD";
    case U::kENS: return "ENS";
    case U::kMNS: return "MNS";
    case U::kMW: return "MW";
    case U::kAU: return "AU";
    case U::kNone: break;
  }
  return "-";
}

std::string ToString(FpId fp) { return std::to_string(fp.group) + "." + std::to_string(fp.index); }

bool IsDefinedFp(FpId fp) {
  return fp.group >= 2 && fp.group <= 11 && fp.index >= 1 && fp.index <= kFpsPerGroup[static_cast<std::size_t>(fp.group)];
}

const std::array<FapInfo, kNumFaps>& Faps() { return kFaps; }

const FapInfo& Fap(int number) {
  if (number < 1 || number > kNumFaps) throw std::out_of_range("FAP number " + std::to_string(number) + " is not in 1..68");
  return kFaps[static_cast<std::size_t>(number - 1)];
}

std::optional<ImageAxis> ImageAxisOf(const FapInfo& fap) {
  if (fap.unit == U::kAU || fap.unit == U::kNone) return std::nullopt;
  switch (fap.direction) {
    case D::kLeft: return ImageAxis{0, +1};
    case D::kRight: return ImageAxis{0, -1};
    case D::kUp: return ImageAxis{1, -1};
    case D::kDown: return ImageAxis{1, +1};
    default: return std::nullopt;
  }
}

const std::vector<int>& Table1Faps() {
  static const std::vector<int> faps = {3,  4,  5,  6,  7,  8,  9,  10, 11, 12, 13, 19, 20, 21, 22, 31, 32,
                                        33, 34, 35, 36, 37, 38, 51, 52, 53, 54, 55, 56, 57, 58, 59, 60};
  return faps;
}

std::string FapColumnName(int number) { return "f" + std::to_string(number) + "_" + std::string(Fap(number).name); }

std::optional<int> ParseFapColumnName(std::string_view column) {
  if (column.size() < 3 || column[0] != 'f') return std::nullopt;
  const auto underscore = column.find('_');
  if (underscore == std::string_view::npos || underscore < 2) return std::nullopt;
  int number = 0;
  for (std::size_t i = 1; i < underscore; ++i) {
    if (column[i] < '0' || column[i] > '9') return std::nullopt;
    number = number * 10 + (column[i] - '0');
    if (number > kNumFaps) return std::nullopt;
  }
  if (number < 1) return std::nullopt;
  if (column.substr(underscore + 1) != Fap(number).name) return std::nullopt;
  return number;
}

}  // namespace fapbayes

// An independent copy of the specification: the FP mapping, the stable
// points and the 33-FAP table of ../shared/reference/fap-measurement.md,
// typed in here by hand, compared entry by entry with the code's tables;
// and for each FAP a landmark pair built from raw coordinates (no code
// table involved) that moves one landmark, checked for value and sign.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "measure/measure.hpp"
#include "mpeg4/faps.hpp"
#include "mpeg4/ibug68.hpp"

namespace fapbayes {
namespace {

// fap-measurement.md section 1: FP, then its 68-point sources.
struct SpecFp {
  int group, index;
  std::vector<int> points;
};
const std::vector<SpecFp> kSpecFps = {
    {2, 1, {8}},        {2, 2, {62}},           {2, 3, {66}},           {2, 4, {64}},     {2, 5, {60}},     {2, 6, {63}},
    {2, 7, {61}},       {2, 8, {65}},           {2, 9, {67}},           {3, 1, {43, 44}}, {3, 2, {37, 38}}, {3, 3, {46, 47}},
    {3, 4, {40, 41}},   {3, 5, {42, 43, 44, 45, 46, 47}},               {3, 6, {36, 37, 38, 39, 40, 41}},   {3, 7, {45}},
    {3, 8, {39}},       {3, 11, {42}},          {3, 12, {36}},          {4, 1, {22}},     {4, 2, {21}},     {4, 3, {24}},
    {4, 4, {19}},       {4, 5, {26}},           {4, 6, {17}},           {8, 1, {51}},     {8, 2, {57}},     {8, 3, {54}},
    {8, 4, {48}},       {8, 5, {52, 53}},       {8, 6, {49, 50}},       {8, 7, {55, 56}}, {8, 8, {58, 59}}, {9, 3, {30}},
    {9, 15, {33}},
};

// Section 2.
const std::vector<int> kSpecStablePoints = {0, 16, 27, 30, 36, 39, 42, 45};

// Section 5: FAP, name, FP, axis, s, unit.
struct SpecFap {
  int number;
  const char* name;
  int group, index;
  char axis;
  int sign;
  const char* unit;
};
const std::vector<SpecFap> kSpecFaps = {
    {3, "open_jaw", 2, 1, 'y', +1, "MNS"},
    {4, "lower_t_midlip", 2, 2, 'y', +1, "MNS"},
    {5, "raise_b_midlip", 2, 3, 'y', -1, "MNS"},
    {6, "stretch_l_cornerlip", 2, 4, 'x', +1, "MW"},
    {7, "stretch_r_cornerlip", 2, 5, 'x', -1, "MW"},
    {8, "lower_t_lip_lm", 2, 6, 'y', +1, "MNS"},
    {9, "lower_t_lip_rm", 2, 7, 'y', +1, "MNS"},
    {10, "raise_b_lip_lm", 2, 8, 'y', -1, "MNS"},
    {11, "raise_b_lip_rm", 2, 9, 'y', -1, "MNS"},
    {12, "raise_l_cornerlip", 2, 4, 'y', -1, "MNS"},
    {13, "raise_r_cornerlip", 2, 5, 'y', -1, "MNS"},
    {19, "close_t_l_eyelid", 3, 1, 'y', +1, "IRISD"},
    {20, "close_t_r_eyelid", 3, 2, 'y', +1, "IRISD"},
    {21, "close_b_l_eyelid", 3, 3, 'y', -1, "IRISD"},
    {22, "close_b_r_eyelid", 3, 4, 'y', -1, "IRISD"},
    {31, "raise_l_i_eyebrow", 4, 1, 'y', -1, "ENS"},
    {32, "raise_r_i_eyebrow", 4, 2, 'y', -1, "ENS"},
    {33, "raise_l_m_eyebrow", 4, 3, 'y', -1, "ENS"},
    {34, "raise_r_m_eyebrow", 4, 4, 'y', -1, "ENS"},
    {35, "raise_l_o_eyebrow", 4, 5, 'y', -1, "ENS"},
    {36, "raise_r_o_eyebrow", 4, 6, 'y', -1, "ENS"},
    {37, "squeeze_l_eyebrow", 4, 1, 'x', -1, "ES"},
    {38, "squeeze_r_eyebrow", 4, 2, 'x', +1, "ES"},
    {51, "lower_t_midlip_o", 8, 1, 'y', +1, "MNS"},
    {52, "raise_b_midlip_o", 8, 2, 'y', -1, "MNS"},
    {53, "stretch_l_cornerlip_o", 8, 3, 'x', +1, "MW"},
    {54, "stretch_r_cornerlip_o", 8, 4, 'x', -1, "MW"},
    {55, "lower_t_lip_lm_o", 8, 5, 'y', +1, "MNS"},
    {56, "lower_t_lip_rm_o", 8, 6, 'y', +1, "MNS"},
    {57, "raise_b_lip_lm_o", 8, 7, 'y', -1, "MNS"},
    {58, "raise_b_lip_rm_o", 8, 8, 'y', -1, "MNS"},
    {59, "raise_l_cornerlip_o", 8, 3, 'y', -1, "MNS"},
    {60, "raise_r_cornerlip_o", 8, 4, 'y', -1, "MNS"},
};

const SpecFp& SpecSource(int group, int index) {
  for (const auto& s : kSpecFps) {
    if (s.group == group && s.index == index) return s;
  }
  throw std::logic_error("no such FP in the spec copy");
}

TEST(Specification, TheFpMappingIsTheDocumentsEntryByEntry) {
  ASSERT_EQ(IbugFpSources().size(), kSpecFps.size());
  for (const auto& s : kSpecFps) {
    const FpSource* code = FindIbugFpSource({s.group, s.index});
    ASSERT_NE(code, nullptr) << s.group << "." << s.index;
    std::vector<int> points = code->points;
    std::sort(points.begin(), points.end());
    EXPECT_EQ(points, s.points) << "FP " << s.group << "." << s.index;
  }
  std::vector<int> stable = IbugStablePoints();
  std::sort(stable.begin(), stable.end());
  EXPECT_EQ(stable, kSpecStablePoints);
}

TEST(Specification, The33FapsAreTheDocumentsEntryByEntry) {
  std::vector<int> numbers;
  for (const auto& s : kSpecFaps) numbers.push_back(s.number);
  EXPECT_EQ(Table1Faps(), numbers);
  for (const auto& s : kSpecFaps) {
    const FapInfo& fap = Fap(s.number);
    EXPECT_EQ(fap.name, s.name) << s.number;
    EXPECT_EQ(fap.fp, (FpId{s.group, s.index})) << s.number;
    EXPECT_EQ(Name(fap.unit), s.unit) << s.number;
    const auto axis = ImageAxisOf(fap);
    ASSERT_TRUE(axis.has_value()) << s.number;
    EXPECT_EQ(axis->axis, s.axis == 'x' ? 0 : 1) << s.number;
    EXPECT_EQ(axis->sign, s.sign) << s.number;
  }
}

// The mean neutral face of data/neutral-face.csv (point,x,y,sd_x,sd_y; ES0 =
// 100, level), read here with a parser of the test's own, placed at (300, 250).
Eigen::Matrix2Xd RawNeutral() {
  std::ifstream in(std::string(FAPBAYES_SOURCE_DIR) + "/data/neutral-face.csv");
  Eigen::Matrix2Xd p(2, 68);
  std::string line;
  int seen = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line.rfind("point", 0) == 0) continue;
    std::stringstream ss(line);
    std::string k, x, y;
    std::getline(ss, k, ',');
    std::getline(ss, x, ',');
    std::getline(ss, y, ',');
    p(0, std::stoi(k)) = 300 + std::stod(x);
    p(1, std::stoi(k)) = 250 + std::stod(y);
    ++seen;
  }
  EXPECT_EQ(seen, 68);
  return p;
}

Eigen::Vector2d MeanOf(const Eigen::Matrix2Xd& p, std::initializer_list<int> idx) {
  Eigen::Vector2d m = Eigen::Vector2d::Zero();
  for (int i : idx) m += p.col(i);
  return m / static_cast<double>(idx.size());
}

// FAPU of section 4, from raw 68-point indices (the face is level, so the
// de-roll of step 3 is the identity up to the file's 4 decimals).
double UnitOf(const Eigen::Matrix2Xd& p, const std::string& unit) {
  const Eigen::Vector2d fp35 = MeanOf(p, {42, 43, 44, 45, 46, 47}), fp36 = MeanOf(p, {36, 37, 38, 39, 40, 41});
  double x0 = 0;
  if (unit == "ES") x0 = fp35.x() - fp36.x();
  if (unit == "IRISD") x0 = ((MeanOf(p, {46, 47}).y() - MeanOf(p, {43, 44}).y()) + (MeanOf(p, {40, 41}).y() - MeanOf(p, {37, 38}).y())) / 2;
  if (unit == "ENS") x0 = p(1, 33) - (fp35.y() + fp36.y()) / 2;
  if (unit == "MNS") x0 = p(1, 62) - p(1, 33);
  if (unit == "MW") x0 = p(0, 54) - p(0, 48);
  return x0 / 1024;
}

TEST(Specification, MovingOneLandmarkMovesItsFapWithTheDocumentsSign) {
  const Eigen::Matrix2Xd raw = RawNeutral();
  LandmarkSet neutral;
  neutral.points = raw;
  neutral.source = "neutral";
  const double k = 2.5;  // pixels, in the landmark's direction along the FAP's axis
  for (std::size_t i = 0; i < kSpecFaps.size(); ++i) {
    const SpecFap& s = kSpecFaps[i];
    const SpecFp& source = SpecSource(s.group, s.index);
    const int landmark = source.points.front();  // one of the FP's points: the FP moves by k / (its number of points)
    LandmarkSet expressive = neutral;
    expressive.points(s.axis == 'x' ? 0 : 1, landmark) += k;
    const Eigen::VectorXd values = MeasureFaps(neutral, expressive, MeasureOptions{}, "pair").values;
    const double expected = s.sign * k / static_cast<double>(source.points.size()) / UnitOf(raw, s.unit);
    EXPECT_NEAR(values[static_cast<Eigen::Index>(i)], expected, 2e-3 * std::abs(expected)) << "FAP " << s.number << " " << s.name;
    for (std::size_t j = 0; j < kSpecFaps.size(); ++j) {
      if (j == i) continue;
      // Another FAP of the same FP and axis would move too; the table has none.
      EXPECT_NEAR(values[static_cast<Eigen::Index>(j)], 0.0, 2e-3 * std::abs(expected)) << "moving landmark " << landmark << " for FAP " << s.number
                                                                                       << " also moved FAP " << kSpecFaps[j].number;
    }
  }
}

}  // namespace
}  // namespace fapbayes

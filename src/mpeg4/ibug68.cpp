#include "mpeg4/ibug68.hpp"

namespace fapbayes {

const std::vector<FpSource>& IbugFpSources() {
  static const std::vector<FpSource> table = {
      {{2, 1}, {8}},
      {{2, 2}, {62}},
      {{2, 3}, {66}},
      {{2, 4}, {64}},
      {{2, 5}, {60}},
      {{2, 6}, {63}},
      {{2, 7}, {61}},
      {{2, 8}, {65}},
      {{2, 9}, {67}},
      {{3, 1}, {43, 44}},
      {{3, 2}, {37, 38}},
      {{3, 3}, {46, 47}},
      {{3, 4}, {40, 41}},
      {{3, 5}, {42, 43, 44, 45, 46, 47}},  // left eye centre, stands in for the pupil
      {{3, 6}, {36, 37, 38, 39, 40, 41}},  // right eye centre
      {{3, 7}, {45}},
      {{3, 8}, {39}},
      {{3, 11}, {42}},
      {{3, 12}, {36}},
      {{4, 1}, {22}},
      {{4, 2}, {21}},
      {{4, 3}, {24}},
      {{4, 4}, {19}},
      {{4, 5}, {26}},
      {{4, 6}, {17}},
      {{8, 1}, {51}},
      {{8, 2}, {57}},
      {{8, 3}, {54}},
      {{8, 4}, {48}},
      {{8, 5}, {52, 53}},
      {{8, 6}, {49, 50}},
      {{8, 7}, {55, 56}},
      {{8, 8}, {58, 59}},
      {{9, 3}, {30}},
      {{9, 15}, {33}},
  };
  return table;
}

const FpSource* FindIbugFpSource(FpId fp) {
  for (const auto& source : IbugFpSources()) {
    if (source.fp == fp) return &source;
  }
  return nullptr;
}

const std::vector<int>& IbugStablePoints() {
  static const std::vector<int> points = {0, 16, 27, 30, 36, 39, 42, 45};
  return points;
}

const std::vector<FpId>& StableFps() {
  static const std::vector<FpId> fps = {{9, 3}, {3, 12}, {3, 8}, {3, 11}, {3, 7}};
  return fps;
}

}  // namespace fapbayes

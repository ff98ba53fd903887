// The 68-point iBUG/300-W/dlib landmark scheme and its mapping to MPEG-4
// feature points: one table, ../shared/reference/fap-measurement.md section 1.
//
// Indices are 0-based iBUG indices. An FP defined as a mean of points (the
// eyelid centres, the pupils, the outer-lip midpoints) is the plain mean of
// those points; synthesis moves every one of them.
#pragma once

#include <array>
#include <vector>

#include "mpeg4/faps.hpp"

namespace fapbayes {

inline constexpr int kNumIbugPoints = 68;

struct FpSource {
  FpId fp;
  std::vector<int> points;  // iBUG indices averaged to make the FP
};

// The 35 FPs that the 68 points give, in FP order.
const std::vector<FpSource>& IbugFpSources();
// nullptr when the 68 points do not give this FP.
const FpSource* FindIbugFpSource(FpId fp);

// Points that expressions do not move, used to fit the rigid head motion:
// face contour at eye level, nose bridge, nose tip, the four eye corners.
const std::vector<int>& IbugStablePoints();  // 0, 16, 27, 30, 36, 39, 42, 45
// For input labelled directly in MPEG-4 FPs: the FPs among those stable
// points (nose tip 9.3 and the eye corners 3.12, 3.8, 3.11, 3.7).
const std::vector<FpId>& StableFps();

}  // namespace fapbayes

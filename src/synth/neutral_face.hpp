// A canonical neutral 68-point face for synthesis: per point a mean and a
// standard deviation (identity variation across people).
//
// Units: the face's own frame, x right, y down, translated so that the
// midpoint of the eye centres (FPs 3.5, 3.6) is the origin and scaled so
// that ES0 = 100 (the eye centres are 100 units apart). The shipped face,
// data/neutral-face.csv, is imported from
// ../shared/reference/ckplus-neutral-shape.csv (the mean of 55 CK+ neutral
// frames) by `fapbayes face import`.
//
// File format: CSV with header point,x,y,sd_x,sd_y and 68 rows in iBUG
// order; lines starting with '#' are comments (provenance).
#pragma once

#include <string>

#include <Eigen/Core>

namespace fapbayes {

struct NeutralFace {
  Eigen::Matrix2Xd mean;  // 2 x 68
  Eigen::Matrix2Xd sd;    // 2 x 68, >= 0
  std::string provenance; // the comment lines, without '#'
};

NeutralFace ParseNeutralFace(std::string_view text, const std::string& where);
NeutralFace ReadNeutralFace(const std::string& path);
std::string FormatNeutralFace(const NeutralFace& face);

// The shipped face (data/neutral-face.csv), looked up next to the source
// tree the library was built from, then beside the executable's ../share.
std::string DefaultNeutralFacePath();

}  // namespace fapbayes

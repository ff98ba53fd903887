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
//
// Principal modes (optional): a file beside it named <stem>-modes.csv
// (data/neutral-face-modes.csv), as ../shared/reference/ckplus-2/
// neutral-shape-modes.csv: header mode,variance,x0,y0,...,x67,y67, one row
// per mode, the variance in units^2 of the frame above and a unit-length
// loading vector. A plausible neutral face is mean + sum_k b_k
// sqrt(variance_k) mode_k with b_k standard normal: real faces vary
// coherently (a wider face is wider everywhere).
#pragma once

#include <string>

#include <Eigen/Core>

namespace fapbayes {

struct NeutralFace {
  Eigen::Matrix2Xd mean;  // 2 x 68
  Eigen::Matrix2Xd sd;    // 2 x 68, >= 0
  std::string provenance; // the comment lines, without '#'
  // Principal modes of identity variation (empty when the face has none).
  Eigen::VectorXd mode_variance;  // K, units^2
  Eigen::MatrixXd modes;          // 136 x K, column k = (x0, y0, ..., x67, y67) of mode k, unit length
};

NeutralFace ParseNeutralFace(std::string_view text, const std::string& where);
// Reads the face and, when <stem>-modes.csv exists beside it, its modes.
NeutralFace ReadNeutralFace(const std::string& path);
std::string FormatNeutralFace(const NeutralFace& face);
// The modes file: parse (into face) and format.
void ParseNeutralFaceModes(std::string_view text, const std::string& where, NeutralFace& face);
std::string FormatNeutralFaceModes(const NeutralFace& face);
std::string ModesPathFor(const std::string& face_path);

// The shipped face (data/neutral-face.csv), looked up next to the source
// tree the library was built from, then beside the executable's ../share.
std::string DefaultNeutralFacePath();

}  // namespace fapbayes

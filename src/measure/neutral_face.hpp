// The mean neutral 68-point face: per point a mean and a standard
// deviation (identity variation across people). It is the reference that a
// face without a neutral picture of the same person is measured against
// (the mean-neutral reference: the measurement of measure.hpp with the mean
// face as the neutral frame), and the identity that synthesis starts from.
//
// Units: the face's own frame, x right, y down, translated so that the
// midpoint of the eye centres (FPs 3.5, 3.6) is the origin and scaled so
// that ES0 = 100 (the eye centres are 100 units apart). The shipped face,
// data/neutral-face.csv, is imported from
// ../shared/reference/ckplus-2/neutral-shape.csv (the mean of 106 CK+
// subjects' neutral frames, the face the mean-neutral statistics were
// measured against) by `fapbayes face import`.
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

#include <exception>
#include <memory>
#include <mutex>
#include <string>

#include <Eigen/Core>

#include "landmarks/landmark_set.hpp"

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

// The shipped face (data/neutral-face.csv): an installed binary's
// ../share/fapbayes/data, else the source tree's (core/paths.hpp).
std::string DefaultNeutralFacePath();

// The mean face as the neutral frame of a measurement: its 68 mean points,
// `source` naming the file.
LandmarkSet MeanFaceLandmarks(const NeutralFace& face, const std::string& source);

// The mean-neutral reference of a batch: the mean face, read from `path`
// the first time a sample needs it (InputError naming the file then).
// Thread-safe; copies share the face.
class MeanFaceReference {
 public:
  explicit MeanFaceReference(std::string path = DefaultNeutralFacePath());
  const LandmarkSet& landmarks() const;
  const std::string& path() const { return state_->path; }

 private:
  struct State {
    std::string path;
    std::once_flag once;
    LandmarkSet landmarks;
    std::exception_ptr error;  // what reading failed with, for every later call
  };
  std::shared_ptr<State> state_;
};

}  // namespace fapbayes

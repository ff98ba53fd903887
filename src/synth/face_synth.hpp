// Landmark synthesis, the inverse of the measurement: a neutral 68-point face
// and the landmarks of an expression given by FAP values.
//
// Units: pixels, image coordinates (x right, y down); FAP values in FAPU.
// A FAP moves every point that defines its FP (an FP that is a mean of
// points moves all of them by the same displacement) along its direction in
// the head frame of the neutral face (de-rolled about the eye midpoint, as
// the measurement does), by value * unit with the unit measured on that
// neutral face. So measuring the result gives the FAPs back (to rounding),
// and with a head pose or noise the measurement's rigid removal is tested.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "landmarks/landmark_set.hpp"
#include "measure/measure.hpp"
#include "measure/neutral_face.hpp"
#include "core/random.hpp"

namespace fapbayes {

struct FaceOptions {
  double face_size = 200.0;  // pixels between the eye centres (ES0) is face_size / 2.3
  bool identity = true;      // draw per-subject variation from the face's sd
  Eigen::Vector2d centre = Eigen::Vector2d(320, 240);  // where the eye midpoint goes
};

// A neutral face in pixels: the mean face (plus identity variation: every
// coordinate drawn from its mean and sd, redrawn when a FAP unit would fall
// below half the mean face's) scaled so that ES0 = face_size / 2.3 and
// placed at `centre`.
LandmarkSet SynthesizeNeutral(const NeutralFace& face, const FaceOptions& options, Random& rng);

// The expressive landmarks: neutral moved by `values` (one per FAP in
// `faps`, FAPU). FAPs that do not move an FP in the image plane, or whose FP
// the 68 points do not give, are ignored. Throws InputError when the
// neutral face is degenerate (see FapuFromNeutral).
LandmarkSet ApplyFaps(const LandmarkSet& neutral, const std::vector<int>& faps, const Eigen::VectorXd& values);
// The same moves applied to `face`, with the head frame and FAP units of
// `frame` (ApplyFaps is ApplyFapsInFrame(neutral, neutral, ...)).
LandmarkSet ApplyFapsInFrame(const LandmarkSet& face, const LandmarkSet& frame, const std::vector<int>& faps, const Eigen::VectorXd& values);

// A single frame for the mean-neutral reference: the face of `identity`
// (a neutral face of its own, e.g. SynthesizeNeutral) showing the
// expression whose FAPs measured against `mean_face` (MeasureFaps with the
// mean face as neutral, the default measurement's steps) are `values`
// exactly. The identity's own offsets from the mean face at the FAPs' points
// are taken off first, so the person's face shape shows everywhere else
// (contour, nose, the other axis of each point). Requires that no FAP moves
// a stable point (true of the 68-point mapping).
LandmarkSet FaceAgainstMeanFace(const LandmarkSet& identity, const LandmarkSet& mean_face, const std::vector<int>& faps, const Eigen::VectorXd& values,
                                const MeasureOptions& measurement = MeasureOptions());

// A random similarity transform: rotation up to max_degrees, scale in
// [1 / max_scale, max_scale], translation up to max_shift pixels, about
// the centre of the points.
LandmarkSet RandomPose(const LandmarkSet& set, Random& rng, double max_degrees = 15.0, double max_scale = 1.2, double max_shift = 30.0);
// Independent Gaussian noise of `sd` pixels on every coordinate.
LandmarkSet AddNoise(const LandmarkSet& set, double sd, Random& rng);

}  // namespace fapbayes

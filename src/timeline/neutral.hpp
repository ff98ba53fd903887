// The neutral reference of a sequence: which face each frame's FAPs are
// measured against (timeline/timeline.hpp says how each kind is chosen).
//
// A neutral made of frames is the per-point median of those frames' faces,
// each rigidly aligned (a similarity on the 68 points) onto the first of
// them. Which frames is the estimator's choice (NeutralEstimator), in two
// forms: offline, seeing the whole sequence; incremental, seeing the faces
// as they arrive and never one ahead (a stream, lag >= 0). Units: pixels,
// image x right, y down; frames are indices into Sequence::frames.
#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "landmarks/landmark_set.hpp"
#include "timeline/sequence.hpp"

namespace fapbayes {

struct NeutralSpec {
  enum class Kind { kFirst, kMean, kAuto, kFile } kind = Kind::kAuto;
  int first = 1;     // kFirst: the number of first frames whose median is the neutral
  std::string file;  // kFile
};
// "first", "first:K" (K >= 1), "mean", "auto", or a path; UsageError otherwise.
NeutralSpec ParseNeutralSpec(const std::string& text);
std::string ToString(const NeutralSpec& spec);

// Chooses the frames a neutral is made of.
class NeutralEstimator {
 public:
  virtual ~NeutralEstimator() = default;
  // Offline: the chosen frames, increasing, seeing the whole sequence.
  virtual std::vector<std::size_t> Offline() const = 0;
  // Incremental: the chosen frames once frame k (the next frame with a
  // face, in order) has arrived; never empty.
  virtual std::vector<std::size_t> Add(std::size_t k) = 0;
};

// first:K. Offline: the first K of `faces` (the frames with a face, in
// order); incremental: the first min(arrived, K).
std::unique_ptr<NeutralEstimator> FirstFrames(std::vector<std::size_t> faces, std::size_t k);

// auto, from each frame's neutral posterior against the mean neutral face
// (NaN: not measured). Offline: NeutralFrames(p_neutral); incremental: the
// frames so far at least 0.5 neutral, else the most neutral so far (the
// earliest of equals), else (nothing measured yet) the first face.
std::unique_ptr<NeutralEstimator> MostNeutralFrames(std::vector<double> p_neutral);

// The offline auto neutral's frames: the indices k with p_neutral[k] >=
// 0.5, or when there are none the tenth of the measured frames (NaN: not
// measured) with the highest p_neutral (at least one; the earlier of
// equals), in increasing order. Empty when none was measured.
std::vector<std::size_t> NeutralFrames(const std::vector<double>& p_neutral);

// The neutral face(s) of a sequence and which frame is measured against which.
struct Neutrals {
  std::vector<LandmarkSet> faces;                 // at least one
  std::vector<std::size_t> of_frame;              // per frame, into faces (empty: every frame the first)
  std::vector<std::vector<std::size_t>> made_of;  // per face, the frames it was made of (empty: a fixed face)
};

// One fixed face (a landmark file, the mean neutral face) for every frame.
Neutrals FixedNeutral(LandmarkSet face);

// The neutral(s) the estimator chooses. Offline: one, the median of its
// choice. Incremental: frame t is measured against an estimate made of
// frames up to t. A new estimate is made when the chosen set has changed
// and has at most 16 frames, or has grown by an eighth of the last
// estimate's frames since it; each is the median of the set's last 256
// frames. `seq` must have a frame with a face.
Neutrals EstimateNeutrals(const Sequence& seq, NeutralEstimator& estimator, bool incremental);

}  // namespace fapbayes

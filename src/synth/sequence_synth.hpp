// Synthetic landmark sequences from animations (synth/animation.hpp): the
// same script's FAP curves applied, frame by frame, to a synthetic face,
// with head motion and landmark noise, so that a sequence's true label per
// frame is known and the whole timeline path can be tested end to end.
//
// Face: a synthetic identity from the neutral-face model (its modes);
// FAPs applied with ApplyFaps (pixels, x right, y down). Head motion (when
// asked): slow in-plane rotation up to 6 degrees, translation up to 12 x 6
// pixels and scale 1 +- 5%, each a sinusoid of its own period (3 to 7 s),
// about the face's centre; then Gaussian noise of `noise` pixels on every
// coordinate. The true label of a frame is its transition's first key
// while the sigmoid progress is below 0.5, the second's from 0.5; a frame
// whose progress is in [0.25, 0.75] is in the transition's central half
// ("in_transition"), where a label is ambiguous by nature.
#pragma once

#include <cstdint>
#include <functional>
#include <ostream>
#include <string>
#include <vector>

#include "landmarks/landmark_set.hpp"
#include "measure/neutral_face.hpp"
#include "synth/animation.hpp"

namespace fapbayes {

struct SequenceSynthOptions {
  double noise = 0.5;      // pixels
  bool head_motion = true;
  double face_size = 200;  // pixels (as synth's)
  std::uint64_t seed = 1;
};

struct SyntheticSequence {
  LandmarkSet neutral;              // the identity at rest
  std::vector<LandmarkSet> frames;  // one per animation frame
  std::vector<double> times;        // seconds
  std::vector<Emotion> truth;
  std::vector<Intensity> truth_intensity;
  std::vector<bool> in_transition;
};

SyntheticSequence SynthesizeSequence(const Animation& animation, const NeutralFace& face, const SequenceSynthOptions& options);

// One frame of it, as ForEachSyntheticFrame makes them.
struct SyntheticFrame {
  std::size_t index = 0;  // from 0
  LandmarkSet landmarks;
  double time = 0;        // seconds
  Emotion truth = Emotion::kNeutral;
  Intensity truth_intensity = Intensity::kStrong;
  bool in_transition = false;
};
// The frames of SynthesizeSequence one at a time, in order, none held
// (`neutral`, when given, receives the identity at rest at the end).
void ForEachSyntheticFrame(const Animation& animation, const NeutralFace& face, const SequenceSynthOptions& options,
                          const std::function<void(const SyntheticFrame&)>& visit, LandmarkSet* neutral = nullptr);

// An OpenFace 2.x CSV of the sequence (frame, face_id, timestamp,
// confidence, success, x_0..x_67, y_0..y_67, spaces after commas) with the
// truth in three more columns: true_emotion, true_intensity, in_transition.
std::string FormatSequenceCsv(const SyntheticSequence& s);
// The same CSV, streamed from the animation frame by frame (memory does not
// grow with the number of frames).
void WriteSequenceCsv(std::ostream& out, const Animation& animation, const NeutralFace& face, const SequenceSynthOptions& options);

}  // namespace fapbayes

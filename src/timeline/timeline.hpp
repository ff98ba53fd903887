// Per-frame emotion timelines of landmark sequences.
//
// Each frame with a face is measured against a neutral reference (FAPU),
// classified (posteriors of the six emotions and neutral), and the
// posteriors are filtered over time (timeline/hmm.hpp). The output per
// frame: the raw and the filtered posteriors, the filtered emotion and
// intensity; and the events: each maximal run of one emotion (not neutral)
// in the filtered labels, with its onset (first frame), apex (the frame of
// its largest FAP norm averaged over 5 frames, the expression's peak; of its
// highest filtered posterior when no frame of the run was measured) and
// offset (last frame).
//
// The neutral reference of a sequence (NeutralSpec):
//  - first: the first frame with a face; first:K: the per-point median of
//    the first K frames with a face, each rigidly aligned (a similarity on
//    the 68 points) onto the first;
//  - a landmark file: that face;
//  - mean: the mean neutral face; frames are classified with the
//    mean-neutral model (which has a neutral class);
//  - auto (the default): the person's own neutral, estimated from the
//    sequence: every frame is classified against the mean neutral face
//    with the mean-neutral model; the frames whose neutral posterior is at
//    least 0.5 (or, when there are none, the tenth of the frames with the
//    highest one, at least one frame) are aligned onto the first of them
//    and their per-point median is the neutral. The frames used are
//    reported. (OpenFace's dynamic models use a median-based neutral too.)
// A stream (lag >= 0) sees no frame ahead, so with auto and first:K its
// neutral is re-estimated as frames arrive: frame t is measured against
// the neutral made of frames up to t (auto: those so far at least 0.5
// neutral, or while there are none the most neutral so far; first:K: the
// first min(t, K) faces), by the estimators' incremental form
// (timeline/neutral.hpp, which says when a new estimate is made). Each
// frame reports how many frames its neutral was made of, and whether it
// was one.
// With an own neutral (every kind but mean) frames are classified with
// the own-neutral model, which has no neutral class: the timeline adds one
// (WithNeutralAtRest): a frame at rest measured against its own neutral
// has FAPs 0, so the class's mean is 0, and its spread is the model's
// pooled within-class covariance at the mild intensity (a mild
// expression's distance from rest is then what tells them apart).
#pragma once

#include <array>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "classify/classifier.hpp"
#include "measure/measure.hpp"
#include "timeline/hmm.hpp"
#include "timeline/neutral.hpp"
#include "timeline/sequence.hpp"

namespace fapbayes {

// The own-neutral model with a neutral class at rest (see above). The model
// must have scatter matrices at mild (else strong); InputError naming `where` otherwise.
Model WithNeutralAtRest(const Model& model, const std::string& where);

struct TimelineFrame {
  long frame = 0;
  double time = 0;
  FrameStatus status = FrameStatus::kRead;
  double fit = 0;
  bool neutral_used = false; // the frame is one of those the neutral (a stream: any of its estimates) was made of
  int neutral_n = 0;         // how many frames the neutral this frame was measured against was made of (0: a file, the mean face)
  bool classified = false;   // false: no face, or it could not be measured (error says why)
  std::string error;
  Eigen::VectorXd faps;      // the measured FAPs (FAPU) when classified
  std::array<double, kNumEmotions> raw{};       // the classifier's posteriors (0 when not classified)
  std::array<double, kNumEmotions> filtered{};  // the filter's
  Emotion emotion = Emotion::kNeutral;          // the filtered class
  Intensity intensity = Intensity::kUnknown;    // the classifier's intensity for that class (unknown when not classified)
};

struct TimelineEvent {
  Emotion emotion;
  std::size_t onset, apex, offset;  // frame indices into Timeline::frames
  double peak = 0;                  // the filtered posterior at the apex
};

struct Timeline {
  std::string source;
  int face_id = 0;
  Reference reference = Reference::kOwnNeutral;
  std::vector<long> neutral_frames;  // the frames the neutral (a stream: any of its estimates) was made of (empty: a file or the mean face)
  std::vector<TimelineFrame> frames;
  std::vector<TimelineEvent> events;
};

struct TimelineOptions {
  NeutralSpec neutral;
  FilterOptions filter;
  int lag = -1;  // -1: offline smoothing (forward-backward); >= 0: a stream's bounded delay in frames
  MeasureOptions measure;
};

// The classifiers and mean face RunTimeline needs for a neutral spec: `own`
// (the own-neutral model with the neutral class at rest) unless the spec
// is mean; `mean` (the mean-neutral model) and the mean neutral face for
// mean and auto. A model is loaded only when it is needed; one of the
// other reference is an InputError naming its `where`.
struct ModelSource {
  std::function<Model()> load;
  std::string where;  // the model's name in messages (its path)
};
struct TimelineClassifiers {
  std::unique_ptr<Classifier> own, mean;
  LandmarkSet mean_face;
};
TimelineClassifiers MakeTimelineClassifiers(const NeutralSpec& spec, const ModelSource& own, const ModelSource& mean, const std::string& mean_face_path,
                                            const ClassifierOptions& options);

// The timeline of one sequence. `own`: a classifier of an own-neutral model
// with the neutral class (WithNeutralAtRest), used unless the spec is mean;
// `mean`: of a mean-neutral model, for mean and auto (may be null otherwise);
// `mean_face`: the mean neutral face's landmarks. Frames that fail (a face
// that cannot be measured) are kept, unclassified, with the reason.
// InputError when the neutral cannot be made (no frame with a face, a bad file).
Timeline RunTimeline(const Sequence& sequence, const Classifier* own, const Classifier* mean, const LandmarkSet& mean_face, const TimelineOptions& options);

// The maximal runs of one emotion (neutral runs are not events) of the filtered labels.
std::vector<TimelineEvent> FindEvents(const std::vector<TimelineFrame>& frames);

}  // namespace fapbayes

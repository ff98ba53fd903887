// Faces and their 68 landmarks in photographs, with dlib: the HOG frontal
// face detector and the 68-point shape predictor
// (/usr/share/dlib/shape_predictor_68_face_landmarks.dat from Debian's
// libdlib-data). The only part of fapbayes that includes dlib.
//
// Faces smaller than the detector's 80-pixel window are found by detecting
// on the image upsampled `upsample` times (dlib's pyramid_up, each doubling
// the size); the boxes are mapped back and the landmarks placed on the
// original image. The detection image is kept within kMaxDetectionPixels
// (memory: besides the picture, about 7 bytes a pixel of it): an
// upsampling that would pass it is done fewer times (a 4000 x 3000 photo is
// doubled once, a 6000 x 4000 one not), and a picture that alone is
// larger is scaled down for the detection (its faces are large; the
// landmarks are still placed on the full picture). Units: pixels of the original image, x right, y down;
// landmarks in iBUG order (the subject's left eye on the image's right).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "landmarks/landmark_set.hpp"

namespace fapbayes {

inline constexpr const char* kDefaultPredictorPath = "/usr/share/dlib/shape_predictor_68_face_landmarks.dat";

inline constexpr std::int64_t kMaxDetectionPixels = std::int64_t{64} * 1000 * 1000;

struct DetectOptions {
  std::string predictor = kDefaultPredictorPath;
  int upsample = 1;         // 0..3
  double threshold = 0.0;   // detector score threshold (dlib's adjust_threshold)
};

struct ImageFaces {
  std::string image;
  int width = 0, height = 0;
  std::vector<LandmarkSet> faces;  // largest box first; box and score in LandmarkSet::box
};

class FaceLandmarker {
 public:
  // Loads the shape predictor once. InputError naming the path and the
  // Debian package that provides it when it is missing or unreadable.
  explicit FaceLandmarker(DetectOptions options);
  ~FaceLandmarker();
  // Thread-safe: each thread gets its own detector; the predictor is shared.
  ImageFaces Detect(const std::string& image_path) const;
  // Out of memory (a huge picture) is an InputError naming `name`.
  ImageFaces DetectImage(const cv::Mat& bgr, const std::string& name) const;
  // The largest face of an image; InputError naming it when there is none.
  LandmarkSet LargestFace(const std::string& image_path) const;
  // The 68 landmarks the shape predictor places in `box` (no detection); the box is kept in the set.
  LandmarkSet FitShape(const cv::Mat& bgr, const FaceBox& box, const std::string& name) const;
  // How much `box` still holds a face: the HOG detector's best score for a
  // face overlapping it (IoU >= 0.3), searched in a crop of twice its size
  // scaled so that the box is about 100 pixels wide; nullopt when the
  // detector finds none down to a score of -1.
  std::optional<double> FaceScore(const cv::Mat& bgr, const FaceBox& box) const;

 private:
  ImageFaces DetectWithin(const cv::Mat& bgr, const std::string& name) const;
  struct Impl;
  DetectOptions options_;
  std::unique_ptr<Impl> impl_;
};

// The image with the face boxes, the 68 points and the MPEG-4 FPs labelled.
// Tracking faces through the frames of a video or an image sequence: the
// largest face (or with `all_faces` every face, each with its own id) is
// detected on the first frame, and again when a track is lost or every
// `redetect` frames (0: only when lost); between detections the shape
// predictor is placed on the box implied by the previous frame's landmarks
// (the detector's box at the last detection, kept relative to the
// landmarks' bounding box). Each frame's fit score is FaceScore of its box;
// below `lost_below` (or no face there) the face is lost on that frame and
// the next frame detects again. At a detection, detected faces are matched
// to the tracks by the overlap (IoU) of their boxes with each track's last
// box: one face, the one overlapping most (the largest when none does);
// all faces, greedily by IoU >= 0.3, and faces matching no track start new
// ones (ids 0, 1, ... in order of appearance; a track found by no face is
// lost on that frame). With all faces, new faces are seen only at
// detections: --redetect picks them up. One tracker per sequence, frames in
// order (not thread-safe; trackers of different sequences may share a landmarker).
struct TrackOptions {
  int redetect = 0;
  double lost_below = -0.5;
  bool all_faces = false;
};
enum class TrackStatus { kDetected, kTracked, kLost };
struct TrackedFace {
  int id = 0;          // the track's id (0 for the one face)
  TrackStatus status = TrackStatus::kLost;
  double fit = 0;      // the fit score (NaN when lost without a face to score)
  LandmarkSet face;    // no points when lost
};
class FaceTracker {
 public:
  FaceTracker(const FaceLandmarker& landmarker, TrackOptions options) : landmarker_(landmarker), options_(options) {}
  // Every track's state at this frame, in id order (tracks appear when their face is first detected).
  std::vector<TrackedFace> NextFaces(const cv::Mat& bgr, const std::string& name);
  // The one face's state (the first track; lost with a NaN fit before any face was found).
  TrackedFace Next(const cv::Mat& bgr, const std::string& name);
  std::size_t detections() const { return detections_; }  // full-frame detections run so far

 private:
  struct Track {
    int id = 0;
    bool tracking = false;
    LandmarkSet previous;
    double rel_left = 0, rel_top = 0, rel_width = 1, rel_height = 1;  // detector box / landmarks' bounding box
  };
  void Detect(const cv::Mat& bgr, const std::string& name, std::vector<TrackedFace>& out);
  const FaceLandmarker& landmarker_;
  TrackOptions options_;
  std::vector<Track> tracks_;
  int since_detection_ = 0;
  std::size_t detections_ = 0;
};

}  // namespace fapbayes

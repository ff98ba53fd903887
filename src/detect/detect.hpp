// Faces and their 68 landmarks in photographs, with dlib: the HOG frontal
// face detector and the 68-point shape predictor
// (/usr/share/dlib/shape_predictor_68_face_landmarks.dat from Debian's
// libdlib-data). The only part of fapbayes that includes dlib.
//
// Faces smaller than the detector's 80-pixel window are found by detecting
// on the image upsampled `upsample` times (dlib's pyramid_up, each doubling
// the size); the boxes are mapped back and the landmarks placed on the
// original image. Units: pixels of the original image, x right, y down;
// landmarks in iBUG order (the subject's left eye on the image's right).
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "landmarks/landmark_set.hpp"

namespace fapbayes {

inline constexpr const char* kDefaultPredictorPath = "/usr/share/dlib/shape_predictor_68_face_landmarks.dat";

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
  struct Impl;
  DetectOptions options_;
  std::unique_ptr<Impl> impl_;
};

// The image with the face boxes, the 68 points and the MPEG-4 FPs labelled.
// Tracking the largest face through the frames of a video or an image
// sequence (after a loss, the detected face that overlaps the track's last
// box most): the face is detected on the first frame, and again when the
// track is lost or every `redetect` frames (0: only when lost); between
// detections the shape predictor is placed on the box implied by the
// previous frame's landmarks (the detector's box at the last detection,
// kept relative to the landmarks' bounding box). Each frame's fit score is
// FaceScore of its box; below `lost_below` (or no face there) the frame is
// lost and the next one detects again. One tracker per sequence, frames in
// order (not thread-safe; trackers of different sequences may share a landmarker).
struct TrackOptions {
  int redetect = 0;
  double lost_below = -0.5;
};
enum class TrackStatus { kDetected, kTracked, kLost };
struct TrackedFace {
  TrackStatus status = TrackStatus::kLost;
  double fit = 0;      // the fit score (NaN when lost without a face to score)
  LandmarkSet face;    // no points when lost
};
class FaceTracker {
 public:
  FaceTracker(const FaceLandmarker& landmarker, TrackOptions options) : landmarker_(landmarker), options_(options) {}
  TrackedFace Next(const cv::Mat& bgr, const std::string& name);
  std::size_t detections() const { return detections_; }  // full-frame detections run so far

 private:
  const FaceLandmarker& landmarker_;
  TrackOptions options_;
  bool tracking_ = false;
  int since_detection_ = 0;
  std::size_t detections_ = 0;
  LandmarkSet previous_;
  double rel_left_ = 0, rel_top_ = 0, rel_width_ = 1, rel_height_ = 1;  // detector box / landmarks' bounding box
};

cv::Mat DrawFaces(const cv::Mat& bgr, const ImageFaces& faces);

// Where to put a text label of size sizes[k] for each face box boxes[k]
// (pixels) so that no two labels overlap and each lies inside the image
// (when it fits): the first free place among just above the box, just
// below it, inside its top edge, then further above and below in steps of a
// label's height. Faces are placed in the order given (largest first).
std::vector<cv::Rect> PlaceLabels(const std::vector<cv::Rect>& boxes, const std::vector<cv::Size>& sizes, cv::Size image);

// The image with each face's box and its label (e.g. "joy 0.97"), placed by PlaceLabels.
cv::Mat DrawLabelledFaces(const cv::Mat& bgr, const std::vector<cv::Rect>& boxes, const std::vector<std::string>& labels);

}  // namespace fapbayes

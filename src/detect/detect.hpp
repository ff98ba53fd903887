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

 private:
  struct Impl;
  DetectOptions options_;
  std::unique_ptr<Impl> impl_;
};

// The image with the face boxes, the 68 points and the MPEG-4 FPs labelled.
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

#include "detect/detect.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <new>
#include <filesystem>
#include <optional>
#include <tuple>

#include <dlib/image_processing.h>
#include <dlib/image_processing/frontal_face_detector.h>
#include <dlib/image_transforms.h>
#include <dlib/opencv.h>
#include <opencv2/imgproc.hpp>

#include "core/error.hpp"
#include "detect/image_io.hpp"
#include "mpeg4/ibug68.hpp"

namespace fapbayes {

struct FaceLandmarker::Impl {
  dlib::shape_predictor predictor;
};

FaceLandmarker::FaceLandmarker(DetectOptions options) : options_(std::move(options)), impl_(std::make_unique<Impl>()) {
  if (options_.upsample < 0 || options_.upsample > 3) throw UsageError("the upsampling must be 0, 1, 2 or 3, found " + std::to_string(options_.upsample));
  const std::string hint = options_.predictor == kDefaultPredictorPath ? " (installed by Debian's libdlib-data: apt-get install libdlib-data)"
                                                                       : " (Debian's libdlib-data provides one at " + std::string(kDefaultPredictorPath) + ")";
  std::error_code ec;
  if (!std::filesystem::is_regular_file(options_.predictor, ec)) {
    throw InputError(options_.predictor, "no shape predictor model file" + hint);
  }
  try {
    dlib::deserialize(options_.predictor) >> impl_->predictor;
  } catch (const std::exception& e) {
    // dlib's message spans lines ("\nERROR: Error deserializing object of type int\n   while deserializing ..."): its first words suffice.
    std::string what = e.what();
    const auto start = what.find_first_not_of(" \n\t");
    what = start == std::string::npos ? std::string() : what.substr(start);
    what = what.substr(0, what.find('\n'));
    if (what.rfind("ERROR: ", 0) == 0) what.erase(0, 7);
    throw InputError(options_.predictor, "cannot read the shape predictor model (not a dlib shape predictor, or damaged: " + what + ")" + hint);
  }
  if (impl_->predictor.num_parts() != 68) {
    throw InputError(options_.predictor, "expected a 68-point shape predictor, found " + std::to_string(impl_->predictor.num_parts()) + " points");
  }
}

FaceLandmarker::~FaceLandmarker() = default;

ImageFaces FaceLandmarker::DetectImage(const cv::Mat& bgr, const std::string& name) const {
  // One picture too large for the memory left fails alone (a batch goes on).
  const auto out_of_memory = [&] {
    return InputError(name, "out of memory searching this " + std::to_string(bgr.cols) + " x " + std::to_string(bgr.rows) + " picture for faces");
  };
  try {
    return DetectWithin(bgr, name);
  } catch (const std::bad_alloc&) {
    throw out_of_memory();
  } catch (const cv::Exception& e) {
    if (e.code != cv::Error::StsNoMem) throw;
    throw out_of_memory();
  }
}

ImageFaces FaceLandmarker::DetectWithin(const cv::Mat& bgr, const std::string& name) const {
  // dlib's detectors keep scratch state: one per thread.
  thread_local dlib::frontal_face_detector detector = dlib::get_frontal_face_detector();
  const dlib::cv_image<dlib::bgr_pixel> image(bgr);
  // The detection image within kMaxDetectionPixels: fewer doublings, and a
  // picture larger than that alone scaled down (its faces are large).
  const double pixels = static_cast<double>(bgr.cols) * static_cast<double>(bgr.rows);
  int upsample = options_.upsample;
  while (upsample > 0 && pixels * std::pow(4.0, upsample) > static_cast<double>(kMaxDetectionPixels)) --upsample;
  const double scale = pixels > static_cast<double>(kMaxDetectionPixels) ? std::sqrt(static_cast<double>(kMaxDetectionPixels) / pixels) : 1.0;
  // Detection on dlib's grey conversion of the picture ((r + g + b) / 3, the
  // intensity the shape predictor reads too).
  dlib::array2d<unsigned char> scaled;
  if (scale < 1) {
    cv::Mat small;
    cv::resize(bgr, small, cv::Size(), scale, scale, cv::INTER_AREA);
    dlib::assign_image(scaled, dlib::cv_image<dlib::bgr_pixel>(small));
  } else {
    dlib::assign_image(scaled, image);
  }
  for (int k = 0; k < upsample; ++k) dlib::pyramid_up(scaled);
  std::vector<dlib::rect_detection> detections;
  detector(scaled, detections, options_.threshold);
  const dlib::pyramid_down<2> pyramid;
  ImageFaces out;
  out.image = name;
  out.width = bgr.cols;
  out.height = bgr.rows;
  const auto original = [&](const dlib::rectangle& r) {
    if (upsample > 0) return dlib::rectangle(pyramid.rect_down(r, static_cast<unsigned>(upsample)));
    if (scale == 1) return r;
    return dlib::rectangle(std::lround(static_cast<double>(r.left()) / scale), std::lround(static_cast<double>(r.top()) / scale),
                           std::lround(static_cast<double>(r.right() + 1) / scale) - 1, std::lround(static_cast<double>(r.bottom() + 1) / scale) - 1);
  };
  for (const auto& d : detections) {
    const dlib::rectangle box = original(d.rect);
    const dlib::full_object_detection shape = impl_->predictor(image, box);
    LandmarkSet set;
    set.points.resize(2, kNumIbugPoints);
    for (int k = 0; k < kNumIbugPoints; ++k) {
      set.points(0, k) = static_cast<double>(shape.part(static_cast<unsigned long>(k)).x());
      set.points(1, k) = static_cast<double>(shape.part(static_cast<unsigned long>(k)).y());
    }
    set.box = FaceBox{static_cast<double>(box.left()), static_cast<double>(box.top()), static_cast<double>(box.width()),
                      static_cast<double>(box.height()), d.detection_confidence};
    set.image = name;
    set.source = name;
    out.faces.push_back(std::move(set));
  }
  std::stable_sort(out.faces.begin(), out.faces.end(),
                   [](const LandmarkSet& a, const LandmarkSet& b) { return a.box->width * a.box->height > b.box->width * b.box->height; });
  for (std::size_t k = 0; k < out.faces.size(); ++k) out.faces[k].source = name + "#" + std::to_string(k + 1);
  return out;
}

ImageFaces FaceLandmarker::Detect(const std::string& image_path) const { return DetectImage(ReadImage(image_path), image_path); }

LandmarkSet FaceLandmarker::FitShape(const cv::Mat& bgr, const FaceBox& box, const std::string& name) const {
  const dlib::cv_image<dlib::bgr_pixel> image(bgr);
  const dlib::rectangle r(static_cast<long>(std::lround(box.left)), static_cast<long>(std::lround(box.top)),
                          static_cast<long>(std::lround(box.left + box.width)) - 1, static_cast<long>(std::lround(box.top + box.height)) - 1);
  const dlib::full_object_detection shape = impl_->predictor(image, r);
  LandmarkSet set;
  set.points.resize(2, kNumIbugPoints);
  for (int k = 0; k < kNumIbugPoints; ++k) {
    set.points(0, k) = static_cast<double>(shape.part(static_cast<unsigned long>(k)).x());
    set.points(1, k) = static_cast<double>(shape.part(static_cast<unsigned long>(k)).y());
  }
  set.box = box;
  set.image = name;
  set.source = name;
  return set;
}

std::optional<double> FaceLandmarker::FaceScore(const cv::Mat& bgr, const FaceBox& box) const {
  thread_local dlib::frontal_face_detector detector = dlib::get_frontal_face_detector();
  const cv::Rect wanted(static_cast<int>(box.left - box.width / 2), static_cast<int>(box.top - box.height / 2), static_cast<int>(2 * box.width),
                        static_cast<int>(2 * box.height));
  const cv::Rect crop = wanted & cv::Rect(0, 0, bgr.cols, bgr.rows);
  if (crop.width < 8 || crop.height < 8 || !(box.width > 0)) return std::nullopt;
  const double scale = 100.0 / box.width;
  cv::Mat small;
  cv::resize(bgr(crop), small, cv::Size(), scale, scale, scale < 1 ? cv::INTER_AREA : cv::INTER_LINEAR);
  const dlib::cv_image<dlib::bgr_pixel> image(small);
  dlib::array2d<unsigned char> grey;
  dlib::assign_image(grey, image);
  std::vector<dlib::rect_detection> found;
  detector(grey, found, -1.0);
  std::optional<double> best;
  const cv::Rect2d target((box.left - crop.x) * scale, (box.top - crop.y) * scale, box.width * scale, box.height * scale);
  for (const auto& d : found) {
    const cv::Rect2d r(static_cast<double>(d.rect.left()), static_cast<double>(d.rect.top()), static_cast<double>(d.rect.width()), static_cast<double>(d.rect.height()));
    const double inter = (r & target).area(), uni = r.area() + target.area() - inter;
    if (uni > 0 && inter / uni >= 0.3 && (!best || d.detection_confidence > *best)) best = d.detection_confidence;
  }
  return best;
}

namespace {
// x, y, width, height of the landmarks' bounding box (at least a pixel each way).
std::array<double, 4> Bounds(const LandmarkSet& s) {
  const Eigen::Vector2d lo = s.points.rowwise().minCoeff(), hi = s.points.rowwise().maxCoeff();
  return {lo.x(), lo.y(), std::max(1.0, hi.x() - lo.x()), std::max(1.0, hi.y() - lo.y())};
}
double BoxIoU(const FaceBox& a, const FaceBox& b) {
  const double w = std::max(0.0, std::min(a.left + a.width, b.left + b.width) - std::max(a.left, b.left));
  const double h = std::max(0.0, std::min(a.top + a.height, b.top + b.height) - std::max(a.top, b.top));
  const double uni = a.width * a.height + b.width * b.height - w * h;
  return uni > 0 ? w * h / uni : 0.0;
}
}  // namespace

void FaceTracker::Detect(const cv::Mat& bgr, const std::string& name, std::vector<TrackedFace>& out) {
  ImageFaces faces = landmarker_.DetectImage(bgr, name);
  ++detections_;
  since_detection_ = 0;
  // Which detection each track takes (-1: none), and which detections are taken.
  std::vector<int> match(tracks_.size(), -1);
  std::vector<bool> taken(faces.faces.size(), false);
  if (!options_.all_faces) {
    if (!faces.faces.empty()) {
      if (tracks_.empty()) {
        tracks_.emplace_back();
        match.push_back(-1);
      }
      std::size_t pick = 0;  // the largest, unless one overlaps the track's last box
      double best = 0;
      for (std::size_t k = 0; tracks_[0].previous.box && k < faces.faces.size(); ++k) {
        const double iou = BoxIoU(*faces.faces[k].box, *tracks_[0].previous.box);
        if (iou > best) best = iou, pick = k;
      }
      match[0] = static_cast<int>(pick);
    }
  } else {
    std::vector<std::tuple<double, std::size_t, std::size_t>> pairs;  // (IoU, track, face)
    for (std::size_t t = 0; t < tracks_.size(); ++t) {
      for (std::size_t k = 0; tracks_[t].previous.box && k < faces.faces.size(); ++k) {
        const double iou = BoxIoU(*faces.faces[k].box, *tracks_[t].previous.box);
        if (iou >= 0.3) pairs.emplace_back(iou, t, k);
      }
    }
    std::stable_sort(pairs.begin(), pairs.end(), [](const auto& x, const auto& y) { return std::get<0>(x) > std::get<0>(y); });
    for (const auto& [iou, t, k] : pairs) {
      if (match[t] < 0 && !taken[k]) match[t] = static_cast<int>(k), taken[k] = true;
    }
    for (std::size_t k = 0; k < faces.faces.size(); ++k) {  // new faces, largest first
      if (taken[k]) continue;
      Track nt;
      nt.id = tracks_.empty() ? 0 : tracks_.back().id + 1;
      tracks_.push_back(std::move(nt));
      match.push_back(static_cast<int>(k));
    }
  }
  for (std::size_t t = 0; t < tracks_.size(); ++t) {
    Track& track = tracks_[t];
    TrackedFace f;
    f.id = track.id;
    if (match[t] < 0) {
      track.tracking = false;
      f.fit = std::nan("");
      out.push_back(std::move(f));
      continue;
    }
    f.face = std::move(faces.faces[static_cast<std::size_t>(match[t])]);
    f.face.source = name;
    f.status = TrackStatus::kDetected;
    f.fit = f.face.box->score.value_or(std::nan(""));
    const auto b = Bounds(f.face);
    const FaceBox& d = *f.face.box;
    track.rel_left = (d.left - b[0]) / b[2];
    track.rel_top = (d.top - b[1]) / b[3];
    track.rel_width = d.width / b[2];
    track.rel_height = d.height / b[3];
    track.previous = f.face;
    track.tracking = true;
    out.push_back(std::move(f));
  }
}

std::vector<TrackedFace> FaceTracker::NextFaces(const cv::Mat& bgr, const std::string& name) {
  std::vector<TrackedFace> out;
  bool detect = tracks_.empty() || (options_.redetect > 0 && since_detection_ >= options_.redetect);
  for (const Track& t : tracks_) detect = detect || !t.tracking;
  if (detect) {
    Detect(bgr, name, out);
    return out;
  }
  ++since_detection_;
  for (Track& track : tracks_) {
    TrackedFace f;
    f.id = track.id;
    const auto b = Bounds(track.previous);
    const FaceBox box{b[0] + track.rel_left * b[2], b[1] + track.rel_top * b[3], track.rel_width * b[2], track.rel_height * b[3], std::nullopt};
    LandmarkSet face = landmarker_.FitShape(bgr, box, name);
    const std::optional<double> score = landmarker_.FaceScore(bgr, box);
    if (!score || *score < options_.lost_below) {
      track.tracking = false;  // the next frame detects again
      f.fit = score.value_or(std::nan(""));
      out.push_back(std::move(f));
      continue;
    }
    face.box->score = *score;
    f.status = TrackStatus::kTracked;
    f.fit = *score;
    f.face = face;
    track.previous = std::move(face);
    out.push_back(std::move(f));
  }
  return out;
}

TrackedFace FaceTracker::Next(const cv::Mat& bgr, const std::string& name) {
  std::vector<TrackedFace> faces = NextFaces(bgr, name);
  if (faces.empty()) {
    TrackedFace lost;
    lost.fit = std::nan("");
    return lost;
  }
  return std::move(faces.front());
}

LandmarkSet FaceLandmarker::LargestFace(const std::string& image_path) const {
  ImageFaces faces = Detect(image_path);
  if (faces.faces.empty()) throw InputError(image_path, "no face found in the photograph");
  LandmarkSet face = std::move(faces.faces.front());
  face.source = image_path;
  return face;
}

}  // namespace fapbayes

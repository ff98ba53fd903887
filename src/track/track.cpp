#include "track/track.hpp"

#include <cmath>
#include <memory>

#include "core/error.hpp"
#include "detect/image_io.hpp"

namespace fapbayes {

SequenceTracker::SequenceTracker(std::string source, const FaceLandmarker& landmarker, TrackOptions options)
    : source_(std::move(source)), tracker_(landmarker, options) {}

void SequenceTracker::Add(const cv::Mat& bgr, const std::string& name, double time) {
  ++frames_;
  times_.push_back(time);
  for (TrackedFace& t : tracker_.NextFaces(bgr, name)) {
    Sequence& s = sequences_[t.id];
    if (s.frames.empty()) {
      s.source = source_;
      s.face_id = t.id;
      s.timestamps = true;
    }
    SequenceFrame f;
    f.frame = static_cast<long>(frames_);
    f.time = time;
    f.fit = t.fit;
    f.status = t.status == TrackStatus::kDetected ? FrameStatus::kDetected : t.status == TrackStatus::kTracked ? FrameStatus::kTracked : FrameStatus::kLost;
    f.landmarks = std::move(t.face);
    s.frames.push_back(std::move(f));
  }
}

std::vector<Sequence> SequenceTracker::Finish() const {
  std::vector<Sequence> out;
  for (const auto& [id, s] : sequences_) out.push_back(s);
  if (out.empty()) {  // never a face: every frame lost, so that the rows say so
    Sequence s;
    s.source = source_;
    s.timestamps = true;
    for (std::size_t k = 0; k < times_.size(); ++k) {
      SequenceFrame f;
      f.frame = static_cast<long>(k) + 1;
      f.time = times_[k];
      f.status = FrameStatus::kLost;
      f.fit = std::nan("");
      s.frames.push_back(std::move(f));
    }
    out.push_back(std::move(s));
  }
  return out;
}

std::vector<Sequence> TrackImageFrames(const std::string& source, const std::vector<std::string>& images, const FaceLandmarker& landmarker,
                                       const TrackOptions& options, double fps, const std::function<void()>& on_frame,
                                       const std::function<void(const InputError&)>& on_unreadable) {
  SequenceTracker tracker(source, landmarker, options);
  cv::Size size(64, 64);
  for (std::size_t k = 0; k < images.size(); ++k) {
    cv::Mat bgr;
    try {
      bgr = ReadImage(images[k]);
      size = bgr.size();
    } catch (const InputError& e) {
      if (!on_unreadable) throw;
      on_unreadable(e);
      bgr = cv::Mat::zeros(size, CV_8UC3);  // a frame without a face: lost, and the track found again after it
    }
    tracker.Add(bgr, images[k], static_cast<double>(k) / fps);
    if (on_frame) on_frame();
  }
  return tracker.Finish();
}

std::vector<Sequence> TrackVideo(VideoReader& video, const FaceLandmarker& landmarker, const TrackOptions& options, double fps, std::size_t max_frames,
                                 const std::function<void()>& on_frame, const std::function<void(const InputError&)>& on_damaged) {
  SequenceTracker tracker(video.name(), landmarker, options);
  const double rate = video.fps() > 0 ? video.fps() : fps;
  cv::Mat frame;
  while (tracker.frames() < max_frames && video.Read(frame)) {
    const double k = static_cast<double>(tracker.frames());
    tracker.Add(frame, video.name() + " frame " + std::to_string(tracker.frames() + 1), k / rate);
    if (on_frame) on_frame();
  }
  if (tracker.frames() == 0) throw InputError(video.name(), "the video has no frames that could be read");
  if (tracker.frames() < max_frames) {  // read to its end
    const std::string damage = video.Damage();
    if (!damage.empty()) {
      if (!on_damaged) throw InputError(video.name(), damage);
      on_damaged(InputError(video.name(), damage));
    }
  }
  return tracker.Finish();
}

}  // namespace fapbayes

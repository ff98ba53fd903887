#include "track/track.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

#include <opencv2/imgproc.hpp>

#include "core/error.hpp"
#include "core/output.hpp"
#include "detect/image_io.hpp"
#include "mpeg4/ibug68.hpp"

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
                                 const std::function<void()>& on_frame) {
  SequenceTracker tracker(video.name(), landmarker, options);
  const double rate = video.fps() > 0 ? video.fps() : fps;
  cv::Mat frame;
  while (tracker.frames() < max_frames && video.Read(frame)) {
    const double k = static_cast<double>(tracker.frames());
    tracker.Add(frame, video.name() + " frame " + std::to_string(tracker.frames() + 1), k / rate);
    if (on_frame) on_frame();
  }
  if (tracker.frames() == 0) throw InputError(video.name(), "the video has no frames that could be read");
  return tracker.Finish();
}

namespace {
// One frame of the drawn video: each face's landmarks, box and label.
cv::Mat DrawFrame(const cv::Mat& bgr, long frame, const std::vector<Sequence>& sequences, const std::vector<Timeline>& timelines, std::vector<std::size_t>& cursor) {
  std::vector<cv::Rect> boxes;
  std::vector<std::string> labels;
  std::vector<const LandmarkSet*> faces;
  for (std::size_t k = 0; k < sequences.size(); ++k) {
    const Sequence& s = sequences[k];
    std::size_t& c = cursor[k];
    while (c < s.frames.size() && s.frames[c].frame < frame) ++c;
    if (c >= s.frames.size() || s.frames[c].frame != frame || !s.frames[c].has_face()) continue;
    const LandmarkSet& face = s.frames[c].landmarks;
    const TimelineFrame& t = timelines[k].frames[c];
    const Eigen::Vector2d lo = face.points.rowwise().minCoeff(), hi = face.points.rowwise().maxCoeff();
    boxes.emplace_back(static_cast<int>(std::floor(lo.x())), static_cast<int>(std::floor(lo.y())), static_cast<int>(std::ceil(hi.x() - lo.x())) + 1,
                       static_cast<int>(std::ceil(hi.y() - lo.y())) + 1);
    char label[96];
    std::snprintf(label, sizeof label, "face %d: %s %.2f", s.face_id, std::string(Name(t.emotion)).c_str(), t.filtered[static_cast<std::size_t>(t.emotion)]);
    labels.emplace_back(label);
    faces.push_back(&face);
  }
  cv::Mat out = DrawLabelledFaces(bgr, boxes, labels);
  const int radius = std::max(1, std::min(out.cols, out.rows) / 300);
  for (const LandmarkSet* f : faces) {
    for (int p = 0; p < kNumIbugPoints; ++p) {
      cv::circle(out, cv::Point(static_cast<int>(std::lround(f->points(0, p))), static_cast<int>(std::lround(f->points(1, p)))), radius, cv::Scalar(255, 160, 0),
                 cv::FILLED, cv::LINE_AA);
    }
  }
  return out;
}
}  // namespace

void DrawTimelineVideo(const std::string& source, const std::vector<std::string>& images, const std::vector<Sequence>& sequences,
                       const std::vector<Timeline>& timelines, double fps, const std::string& output) {
  if (sequences.size() != timelines.size()) throw std::invalid_argument("DrawTimelineVideo: one timeline per sequence");
  for (std::size_t k = 0; k < sequences.size(); ++k) {
    if (sequences[k].frames.size() != timelines[k].frames.size()) throw std::invalid_argument("DrawTimelineVideo: a timeline's frames are its sequence's");
  }
  std::unique_ptr<VideoReader> video;
  if (images.empty()) {
    video = VideoReader::OpenFile(source);
    if (video->fps() > 0) fps = video->fps();
  }
  const std::string target = FollowLinks(output);  // a link is kept; where it leads is replaced
  const TemporaryPath temp(TemporaryPathBeside(target, /*keep_extension=*/true));  // the writer picks the container by the extension
  std::unique_ptr<VideoWriter> writer;
  std::vector<std::size_t> cursor(sequences.size(), 0);
  cv::Size size;
  long written = 0;
  cv::Mat frame;
  for (long f = 1;; ++f) {
    if (video) {
      if (!video->Read(frame)) break;
    } else {
      if (static_cast<std::size_t>(f) > images.size()) break;
      try {
        frame = ReadImage(images[static_cast<std::size_t>(f) - 1]);
      } catch (const InputError&) {
        if (!writer) throw;  // (TrackImageFrames reported it; a frame that cannot be read is drawn black)
        frame = cv::Mat::zeros(size, CV_8UC3);
      }
    }
    if (!writer) {
      size = frame.size();
      writer = std::make_unique<VideoWriter>(temp.path(), fps, size.width, size.height);
    }
    cv::Mat drawn = DrawFrame(frame, f, sequences, timelines, cursor);
    if (drawn.size() != size) cv::resize(drawn, drawn, size);  // image frames of another size: the first frame's
    writer->Write(drawn);
    ++written;
  }
  if (!writer) throw InputError(source, "no frame could be read again to draw");
  writer.reset();  // closes the file
  // The writer does not report failed writes (a full disk): the file is read back, and must hold every frame.
  long readable = 0;
  try {
    const auto check = VideoReader::OpenFile(temp.path());
    while (check->Read(frame)) ++readable;
  } catch (const InputError&) {
    readable = 0;  // not even its header could be read
  }
  if (readable != written) {
    throw InputError(output, "write error (disk full?): " + std::to_string(readable) + " of " + std::to_string(written) +
                                 " drawn frames could be read back; nothing was written");
  }
  std::error_code ec;
  std::filesystem::rename(temp.path(), target, ec);
  if (ec) throw InputError(output, "cannot create output file: " + ec.message());
}

}  // namespace fapbayes

#include "render/render.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

#include <opencv2/imgproc.hpp>

#include "codec/video.hpp"
#include "core/error.hpp"
#include "core/output.hpp"
#include "detect/image_io.hpp"
#include "landmarks/landmark_set.hpp"
#include "mpeg4/ibug68.hpp"

namespace fapbayes {

cv::Mat DrawFaces(const cv::Mat& bgr, const ImageFaces& faces) {
  cv::Mat out = bgr.clone();
  const double scale = std::max(1.0, std::min(out.cols, out.rows) / 500.0);
  for (std::size_t k = 0; k < faces.faces.size(); ++k) {
    const LandmarkSet& f = faces.faces[k];
    const FaceBox& b = *f.box;
    cv::rectangle(out, cv::Rect(static_cast<int>(b.left), static_cast<int>(b.top), static_cast<int>(b.width), static_cast<int>(b.height)),
                  cv::Scalar(0, 200, 0), static_cast<int>(std::lround(scale)));
    char label[64];
    std::snprintf(label, sizeof label, "face %zu (%.2f)", k + 1, b.score.value_or(0.0));
    cv::putText(out, label, cv::Point(static_cast<int>(b.left), static_cast<int>(b.top) - 4), cv::FONT_HERSHEY_SIMPLEX, 0.4 * scale,
                cv::Scalar(0, 200, 0), 1, cv::LINE_AA);
    for (int p = 0; p < kNumIbugPoints; ++p) {
      cv::circle(out, cv::Point(static_cast<int>(std::lround(f.points(0, p))), static_cast<int>(std::lround(f.points(1, p)))),
                 static_cast<int>(std::max(1.0, scale)), cv::Scalar(255, 160, 0), cv::FILLED, cv::LINE_AA);
    }
    const FeaturePoints fps = ToFeaturePoints(f);
    const bool small = b.width < 120;
    for (const auto& source : IbugFpSources()) {
      const Eigen::Vector2d& p = fps.At(source.fp);
      const cv::Point at(static_cast<int>(std::lround(p.x())), static_cast<int>(std::lround(p.y())));
      cv::circle(out, at, static_cast<int>(std::max(1.0, 1.5 * scale)), cv::Scalar(0, 0, 255), cv::FILLED, cv::LINE_AA);
      if (!small) cv::putText(out, ToString(source.fp), at + cv::Point(3, -3), cv::FONT_HERSHEY_SIMPLEX, 0.3 * scale, cv::Scalar(0, 0, 255), 1, cv::LINE_AA);
    }
  }
  return out;
}

std::vector<cv::Rect> PlaceLabels(const std::vector<cv::Rect>& boxes, const std::vector<cv::Size>& sizes, cv::Size image) {
  std::vector<cv::Rect> placed;
  const cv::Rect frame(0, 0, image.width, image.height);
  for (std::size_t k = 0; k < boxes.size(); ++k) {
    const cv::Rect& b = boxes[k];
    const cv::Size z = sizes[k];
    const auto clamp_x = [&](int x) { return std::max(0, std::min(x, image.width - z.width)); };
    std::vector<cv::Rect> candidates = {cv::Rect(clamp_x(b.x), b.y - z.height - 2, z.width, z.height),
                                        cv::Rect(clamp_x(b.x), b.y + b.height + 2, z.width, z.height),
                                        cv::Rect(clamp_x(b.x), b.y + 2, z.width, z.height)};
    // Beside the box too (left, right), at its top and its bottom.
    for (int y : {b.y, b.y + b.height - z.height}) {
      candidates.emplace_back(b.x - z.width - 2, y, z.width, z.height);
      candidates.emplace_back(b.x + b.width + 2, y, z.width, z.height);
    }
    for (int step = 1; step <= 2 * static_cast<int>(boxes.size()) + 2; ++step) {
      candidates.emplace_back(clamp_x(b.x), b.y - z.height - 2 - step * (z.height + 2), z.width, z.height);
      candidates.emplace_back(clamp_x(b.x), b.y + b.height + 2 + step * (z.height + 2), z.width, z.height);
    }
    // Free: inside the image (if asked), over no label placed and (if asked) over no other face.
    const auto free = [&](const cv::Rect& r, bool inside, bool off_faces) {
      if (inside && (r & frame) != r) return false;
      for (const cv::Rect& p : placed) {
        if ((r & p).area() > 0) return false;
      }
      for (std::size_t j = 0; off_faces && j < boxes.size(); ++j) {
        if (j != k && (r & boxes[j]).area() > 0) return false;
      }
      return true;
    };
    std::optional<cv::Rect> chosen;
    for (const auto& [inside, off_faces] : {std::pair{true, true}, std::pair{false, true}, std::pair{true, false}, std::pair{false, false}}) {
      for (const cv::Rect& c : candidates) {  // off other faces and inside the image if at all possible
        if (!chosen && free(c, inside, off_faces)) chosen = c;
      }
    }
    if (!chosen) {  // below everything placed so far
      int bottom = 0;
      for (const cv::Rect& p : placed) bottom = std::max(bottom, p.y + p.height + 2);
      chosen = cv::Rect(clamp_x(b.x), bottom, z.width, z.height);
    }
    placed.push_back(*chosen);
  }
  return placed;
}

cv::Mat DrawLabelledFaces(const cv::Mat& bgr, const std::vector<cv::Rect>& boxes, const std::vector<std::string>& labels) {
  cv::Mat out = bgr.clone();
  const double scale = std::max(1.0, std::min(out.cols, out.rows) / 600.0);
  const double font = 0.45 * scale;
  const int thickness = static_cast<int>(std::lround(scale));
  std::vector<cv::Size> sizes;
  std::vector<int> baselines;
  for (const std::string& label : labels) {
    int baseline = 0;
    const cv::Size t = cv::getTextSize(label, cv::FONT_HERSHEY_SIMPLEX, font, thickness, &baseline);
    sizes.emplace_back(t.width + 6, t.height + baseline + 6);
    baselines.push_back(baseline);
  }
  const std::vector<cv::Rect> at = PlaceLabels(boxes, sizes, out.size());
  for (std::size_t k = 0; k < boxes.size(); ++k) {
    cv::rectangle(out, boxes[k], cv::Scalar(0, 200, 0), std::max(1, thickness));
    const cv::Rect& r = at[k];
    // A leader line from the label to its box when the label is not next to it.
    const cv::Point label_mid(r.x + r.width / 2, r.y + r.height / 2), box_top(boxes[k].x + boxes[k].width / 2, boxes[k].y);
    if (std::abs(label_mid.y - box_top.y) > r.height * 2 && std::abs(label_mid.y - (boxes[k].y + boxes[k].height)) > r.height * 2) {
      cv::line(out, label_mid, box_top, cv::Scalar(0, 200, 0), 1, cv::LINE_AA);
    }
    cv::rectangle(out, r, cv::Scalar(0, 0, 0), cv::FILLED);
    cv::putText(out, labels[k], cv::Point(r.x + 3, r.y + r.height - 3 - baselines[k]), cv::FONT_HERSHEY_SIMPLEX, font, cv::Scalar(255, 255, 255), thickness,
                cv::LINE_AA);
  }
  return out;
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

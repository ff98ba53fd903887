// Face sequences from images: the frames of a video file, a camera or a
// folder of image frames, with the faces tracked through them (FaceTracker:
// detection, then the shape predictor placed from frame to frame), as the
// landmark sequences the timeline stage reads (render/render.hpp draws
// their timelines).
//
// Units: pixels, image x right, y down; times in seconds (a video's own
// frame rate, else the `fps` given). Frames are numbered from 1. Each
// tracked face is a Sequence of its own (face_id the track's id), starting
// at the frame where the face was first detected; a frame where the track
// is lost is in the sequence without landmarks (status lost).
#pragma once

#include <cstddef>
#include <functional>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "core/error.hpp"
#include "codec/video.hpp"
#include "detect/detect.hpp"
#include "timeline/sequence.hpp"

namespace fapbayes {

// Frames in time order -> one Sequence per tracked face.
class SequenceTracker {
 public:
  SequenceTracker(std::string source, const FaceLandmarker& landmarker, TrackOptions options);
  void Add(const cv::Mat& bgr, const std::string& name, double time);
  std::size_t frames() const { return frames_; }
  std::size_t detections() const { return tracker_.detections(); }
  // The sequences, in id order; a source where no face was ever found gives
  // one sequence of lost frames (so that every frame is reported).
  std::vector<Sequence> Finish() const;

 private:
  std::string source_;
  FaceTracker tracker_;
  std::size_t frames_ = 0;
  std::vector<double> times_;
  std::map<int, Sequence> sequences_;
};

// A folder of image frames (the paths in frame order), frame k at time (k - 1) / fps.
// `on_frame` (optional) is called after each frame, on the calling thread (progress).
// A frame that cannot be read is an InputError, unless `on_unreadable` is
// given: then it is told, and the frame is one without a face (lost).
std::vector<Sequence> TrackImageFrames(const std::string& source, const std::vector<std::string>& images, const FaceLandmarker& landmarker,
                                       const TrackOptions& options, double fps, const std::function<void()>& on_frame = {},
                                       const std::function<void(const InputError&)>& on_unreadable = {});
// A video file or a camera, read to its end or `max_frames`; InputError when no frame could be read.
// A file that shows itself damaged or cut once read (VideoReader::Damage)
// is an InputError too, unless `on_damaged` is given: then it is told, and
// the frames that could be read are tracked.
std::vector<Sequence> TrackVideo(VideoReader& video, const FaceLandmarker& landmarker, const TrackOptions& options, double fps,
                                 std::size_t max_frames = std::numeric_limits<std::size_t>::max(), const std::function<void()>& on_frame = {},
                                 const std::function<void(const InputError&)>& on_damaged = {});

}  // namespace fapbayes

// Video files, cameras and MJPG AVI output through OpenCV's videoio, kept in
// a module loaded on first use (libfapbayes_video.so; FAPBAYES_VIDEO names
// another place), as the image codecs are (codec.hpp).
//
// Frames are 8-bit BGR, rows top to bottom; times in seconds.
#pragma once

#include <cstddef>
#include <memory>
#include <string>

#include <opencv2/core.hpp>

namespace fapbayes {

inline constexpr double kMaxVideoFps = 1000;

class VideoReader {
 public:
  // A video file; InputError naming it when it cannot be opened.
  static std::unique_ptr<VideoReader> OpenFile(const std::string& path);
  // Camera `index` (0 = the first); InputError when there is none.
  static std::unique_ptr<VideoReader> OpenCamera(int index);
  ~VideoReader();
  // The next frame; false at the end.
  bool Read(cv::Mat& frame);
  // 0 when the source does not say, or says more than kMaxVideoFps (a
  // broken header: the caller's fallback rate is then used).
  double fps() const;
  // After reading a file to its end: what shows it damaged or cut, "" when
  // nothing does. Fewer than 90% of the frames its container announces
  // were read (containers that estimate the count from the duration are
  // off by a few percent: 95 of 98 in a real clip), or a frame rate above
  // kMaxVideoFps. Cameras: always "".
  std::string Damage() const;
  double position() const;  // seconds of the last frame read; -1 when unknown
  const std::string& name() const { return name_; }

 private:
  VideoReader(void* handle, std::string name) : handle_(handle), name_(std::move(name)) {}
  void* handle_;
  std::string name_;
  std::size_t frames_read_ = 0;
  bool camera_ = false;
};

class VideoWriter {
 public:
  // An MJPG AVI; InputError naming the path when it cannot be made.
  VideoWriter(const std::string& path, double fps, int width, int height);
  ~VideoWriter();
  void Write(const cv::Mat& frame);  // InputError on failure

 private:
  void* handle_;
  std::string path_;
};

// True for names that look like videos (.avi .mp4 .mkv .mov .webm .mpg .mpeg .m4v .wmv).
bool IsVideoPath(const std::string& path);

}  // namespace fapbayes

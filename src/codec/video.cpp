#include "codec/video.hpp"

#include <dlfcn.h>

#include <algorithm>
#include <filesystem>
#include <mutex>
#include <optional>

#include "codec/codec.hpp"
#include "codec/module/video_module.hpp"
#include "core/error.hpp"
#include "core/text.hpp"

namespace fapbayes {

namespace {
struct Video {
  decltype(&fapbayes_video_open) open = nullptr;
  decltype(&fapbayes_video_read) read = nullptr;
  decltype(&fapbayes_video_fps) fps = nullptr;
  decltype(&fapbayes_video_frame_count) frame_count = nullptr;
  decltype(&fapbayes_video_position) position = nullptr;
  decltype(&fapbayes_video_close) close = nullptr;
  decltype(&fapbayes_video_writer_open) writer_open = nullptr;
  decltype(&fapbayes_video_write) write = nullptr;
  decltype(&fapbayes_video_writer_close) writer_close = nullptr;
};

const Video& Get() {
  static std::mutex mutex;
  static std::optional<Video> video;
  const std::lock_guard<std::mutex> lock(mutex);
  if (!video) {
#ifdef FAPBAYES_VIDEO_MODULE
    const char* compiled = FAPBAYES_VIDEO_MODULE;
#else
    const char* compiled = nullptr;
#endif
    void* h = OpenModule("libfapbayes_video.so", "FAPBAYES_VIDEO", compiled, "fapbayes_video_abi", FAPBAYES_VIDEO_ABI,
                         {"fapbayes_video_open", "fapbayes_video_read", "fapbayes_video_fps", "fapbayes_video_frame_count", "fapbayes_video_position", "fapbayes_video_close",
                          "fapbayes_video_writer_open", "fapbayes_video_write", "fapbayes_video_writer_close"},
                         "the video module");
    Video v;
    v.open = reinterpret_cast<decltype(v.open)>(::dlsym(h, "fapbayes_video_open"));
    v.read = reinterpret_cast<decltype(v.read)>(::dlsym(h, "fapbayes_video_read"));
    v.fps = reinterpret_cast<decltype(v.fps)>(::dlsym(h, "fapbayes_video_fps"));
    v.frame_count = reinterpret_cast<decltype(v.frame_count)>(::dlsym(h, "fapbayes_video_frame_count"));
    v.position = reinterpret_cast<decltype(v.position)>(::dlsym(h, "fapbayes_video_position"));
    v.close = reinterpret_cast<decltype(v.close)>(::dlsym(h, "fapbayes_video_close"));
    v.writer_open = reinterpret_cast<decltype(v.writer_open)>(::dlsym(h, "fapbayes_video_writer_open"));
    v.write = reinterpret_cast<decltype(v.write)>(::dlsym(h, "fapbayes_video_write"));
    v.writer_close = reinterpret_cast<decltype(v.writer_close)>(::dlsym(h, "fapbayes_video_writer_close"));
    video = v;
  }
  return *video;
}
}  // namespace

std::unique_ptr<VideoReader> VideoReader::OpenFile(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path, "no such video file");
  std::string error;
  void* h = Get().open(path.c_str(), -1, &error);
  if (!h) throw InputError(path, "cannot read the video: " + error);
  return std::unique_ptr<VideoReader>(new VideoReader(h, path));
}

std::unique_ptr<VideoReader> VideoReader::OpenCamera(int index) {
  std::string error;
  void* h = Get().open("", index, &error);
  const std::string name = "camera " + std::to_string(index);
  if (!h) throw InputError(name, "cannot open the camera: " + error);
  auto reader = std::unique_ptr<VideoReader>(new VideoReader(h, name));
  reader->camera_ = true;
  return reader;
}

VideoReader::~VideoReader() { Get().close(handle_); }
bool VideoReader::Read(cv::Mat& frame) {
  const bool ok = Get().read(handle_, &frame);
  if (ok) ++frames_read_;
  return ok;
}

double VideoReader::fps() const {
  const double fps = Get().fps(handle_);
  return fps > 0 && fps <= kMaxVideoFps ? fps : 0;
}

std::string VideoReader::Damage() const {
  if (camera_) return "";
  const double announced = Get().frame_count(handle_);
  const double raw_fps = Get().fps(handle_);
  if (raw_fps > kMaxVideoFps) {
    return "damaged video header: a frame rate of " + FormatNumber(raw_fps) + " fps (times are counted at the fallback rate); " +
           std::to_string(frames_read_) + " frames read";
  }
  if (announced > 0 && static_cast<double>(frames_read_) < 0.9 * announced) {
    return "damaged or cut video: its container announces " + FormatNumber(announced) + " frames, " + std::to_string(frames_read_) +
           " could be read (the timeline has those)";
  }
  return "";
}
double VideoReader::position() const { return Get().position(handle_); }

VideoWriter::VideoWriter(const std::string& path, double fps, int width, int height) : path_(path) {
  std::string error;
  handle_ = Get().writer_open(path.c_str(), fps, width, height, &error);
  if (!handle_) throw InputError(path, "cannot write the video: " + error);
}
VideoWriter::~VideoWriter() { Get().writer_close(handle_); }
void VideoWriter::Write(const cv::Mat& frame) {
  if (!Get().write(handle_, &frame)) throw InputError(path_, "cannot write a frame of the video");
}

bool IsVideoPath(const std::string& path) {
  const auto dot = path.rfind('.');
  if (dot == std::string::npos) return false;
  const std::string ext = ToLower(std::string_view(path).substr(dot + 1));
  for (const char* v : {"avi", "mp4", "mkv", "mov", "webm", "mpg", "mpeg", "m4v", "wmv"}) {
    if (ext == v) return true;
  }
  return false;
}

}  // namespace fapbayes

// libfapbayes_video.so: OpenCV's videoio behind C entry points (video_module.hpp).
#include "codec/module/video_module.hpp"

#include <dlfcn.h>

#include <opencv2/core/utils/logger.hpp>
#include <opencv2/videoio.hpp>

namespace {
// FFmpeg's own messages ("[mjpeg @ 0x55...] overread 8") are raw decoder
// chatter: damage is reported by fapbayes itself (VideoReader::Damage), so
// FFmpeg is told to print only fatal errors. libavutil is already loaded by
// OpenCV's videoio; Debian 12's soname (another system keeps FFmpeg's level).
void QuietFfmpeg() {
  void* avutil = ::dlopen("libavutil.so.57", RTLD_NOW | RTLD_NOLOAD);
  if (!avutil) return;
  if (auto set_level = reinterpret_cast<void (*)(int)>(::dlsym(avutil, "av_log_set_level"))) set_level(8);  // AV_LOG_FATAL
  ::dlclose(avutil);
}
}  // namespace

extern "C" {

int fapbayes_video_abi() { return FAPBAYES_VIDEO_ABI; }

void* fapbayes_video_open(const char* path, int camera, std::string* error) {
  // OpenCV's own warnings ("[ WARN:0@3.397] ... can't open camera by index") are not for the user: what failed is said by *error.
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_ERROR);
  try {
    // Files through FFmpeg (then OpenCV's own MJPEG reader), cameras through
    // V4L2: never GStreamer, whose plugin registry leaks at exit (libusb) and
    // makes every video read slow to start.
    auto* v = new cv::VideoCapture();
    bool ok = camera >= 0 ? v->open(camera, cv::CAP_V4L2) : v->open(path, cv::CAP_FFMPEG);
    QuietFfmpeg();  // after the open: OpenCV sets FFmpeg's level when its backend starts
    if (!ok && camera < 0) ok = v->open(path, cv::CAP_OPENCV_MJPEG);
    if (ok && v->isOpened()) return v;
    delete v;
    *error = camera >= 0 ? "no such camera, or it cannot be opened" : "OpenCV cannot open it as a video (missing, unreadable or in a format it does not decode)";
  } catch (const cv::Exception& e) {
    *error = e.msg;
  }
  return nullptr;
}

bool fapbayes_video_read(void* video, cv::Mat* frame) {
  try {
    return static_cast<cv::VideoCapture*>(video)->read(*frame) && !frame->empty();
  } catch (const cv::Exception&) {
    return false;
  }
}

double fapbayes_video_fps(void* video) { return static_cast<cv::VideoCapture*>(video)->get(cv::CAP_PROP_FPS); }

double fapbayes_video_frame_count(void* video) { return static_cast<cv::VideoCapture*>(video)->get(cv::CAP_PROP_FRAME_COUNT); }

double fapbayes_video_position(void* video) {
  const double ms = static_cast<cv::VideoCapture*>(video)->get(cv::CAP_PROP_POS_MSEC);
  return ms >= 0 ? ms / 1000.0 : -1.0;
}

void fapbayes_video_close(void* video) { delete static_cast<cv::VideoCapture*>(video); }

void* fapbayes_video_writer_open(const char* path, double fps, int width, int height, std::string* error) {
  try {
    auto* w = new cv::VideoWriter(path, cv::CAP_OPENCV_MJPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), fps, cv::Size(width, height), true);
    if (w->isOpened()) return w;
    delete w;
    *error = "OpenCV cannot write an MJPG AVI there";
  } catch (const cv::Exception& e) {
    *error = e.msg;
  }
  return nullptr;
}

bool fapbayes_video_write(void* writer, const cv::Mat* frame) {
  try {
    static_cast<cv::VideoWriter*>(writer)->write(*frame);
    return true;
  } catch (const cv::Exception&) {
    return false;
  }
}

void fapbayes_video_writer_close(void* writer) { delete static_cast<cv::VideoWriter*>(writer); }

}  // extern "C"

// The functions libfapbayes_video.so exports (C names, for dlsym): OpenCV's
// videoio behind a handful of entry points, in a module of its own for the
// reason the image codecs are (codec/codec.hpp): videoio brings FFmpeg and
// GStreamer, which commands that never read a video should not load.
#pragma once

#include <string>

#include <opencv2/core.hpp>

#define FAPBAYES_VIDEO_ABI 2

extern "C" {
int fapbayes_video_abi();
// A file (camera < 0) or camera `camera`; nullptr and *error when it cannot be opened.
void* fapbayes_video_open(const char* path, int camera, std::string* error);
// The next frame (8-bit BGR); false at the end or on a read error.
bool fapbayes_video_read(void* video, cv::Mat* frame);
double fapbayes_video_fps(void* video);       // 0 when unknown
double fapbayes_video_frame_count(void* video);  // the frames the container announces; <= 0 when it does not say
double fapbayes_video_position(void* video);  // seconds of the last frame read, -1 when unknown
void fapbayes_video_close(void* video);
// An MJPG AVI writer; nullptr and *error when it cannot be made.
void* fapbayes_video_writer_open(const char* path, double fps, int width, int height, std::string* error);
bool fapbayes_video_write(void* writer, const cv::Mat* frame);
void fapbayes_video_writer_close(void* writer);
}

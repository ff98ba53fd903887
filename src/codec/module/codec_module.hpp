// The functions libfapbayes_codecs.so exports (C names, so dlsym finds them
// unmangled). Both sides are built from the same tree with the same compiler
// and OpenCV, so C++ types pass through. Each returns false and sets *error
// (OpenCV's message) when OpenCV throws or gives nothing.
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

// Incremented whenever a signature below changes.
#define FAPBAYES_CODECS_ABI 1

extern "C" {
int fapbayes_codecs_abi();
bool fapbayes_codecs_encode_png(const cv::Mat* image, std::vector<unsigned char>* png, std::string* error);
bool fapbayes_codecs_decode_colour(const std::vector<unsigned char>* bytes, cv::Mat* image, std::string* error);
}

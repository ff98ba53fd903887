// Image files: PNG encoding and JPEG/PNG/BMP decoding with OpenCV's
// imgcodecs, kept in a module of its own (libfapbayes_codecs.so) that is
// loaded on first use.
//
// Why a module: imgcodecs brings in about 120 shared libraries (GDAL, GDCM,
// libheif, poppler, ...) whose loading and initialisation take about 0.1 s
// per process, ten times what the rest of fapbayes needs to start. Commands
// that touch no image (classify, extract, train, ...) run without them; a
// script that runs fapbayes once per file does not pay for images it never
// reads.
//
// Where the module is looked for: the path in the environment variable
// FAPBAYES_CODECS if it is set (for installs that put it elsewhere), else
// next to the executable, then where the build put it (FAPBAYES_CODECS_MODULE
// at compile time). Not finding it is a std::runtime_error naming every place
// tried; each image read or written after that tries again.
//
// Images are OpenCV matrices, 8-bit BGR (or grey), rows top to bottom.
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace fapbayes {

// The PNG file of an 8-bit image; InputError naming `where` when OpenCV
// cannot encode it.
std::vector<unsigned char> EncodePng(const cv::Mat& image, const std::string& where);

// cv::imdecode(bytes, IMREAD_COLOR): the EXIF orientation is applied. A
// JPEG whose data libjpeg finds damaged (any warning: corrupt entropy data,
// a premature end) is refused, with libjpeg's message, where OpenCV would
// print it and decode what it could. An
// empty result (not decodable) or an OpenCV error is an InputError naming
// `where` with `format` ("JPEG", ...) in the message.
cv::Mat DecodeColourImage(const std::vector<unsigned char>& bytes, const std::string& format, const std::string& where);

// The loader of the modules (this one and the video module, codec/video.hpp):
// the path in the environment variable `env` if set (only that), else
// `file_name` next to the executable, then `compiled` (where the build put
// it). The module must export `abi_symbol` returning `abi_version` and every
// name in `symbols`. Returns the dlopen handle (never closed); throws
// std::runtime_error naming `what` and every place tried.
void* OpenModule(const std::string& file_name, const char* env, const char* compiled, const char* abi_symbol, int abi_version,
                 const std::vector<std::string>& symbols, const std::string& what);

}  // namespace fapbayes

// Reading photographs safely: JPEG, PNG or BMP, grey or colour, EXIF
// orientation respected (OpenCV's decoder), checked before decoding so that
// bad files get a clear error naming them and never an unbounded allocation:
// not an image, an empty file, a truncated JPEG or PNG, dimensions over
// kMaxImagePixels (e.g. a 100000 x 100000 header) are all InputErrors.
// Pixels: image coordinates, x right, y down.
#pragma once

#include <cstdint>
#include <string>

#include <opencv2/core.hpp>

namespace fapbayes {

inline constexpr std::int64_t kMaxImagePixels = std::int64_t{200} * 1000 * 1000;  // 200 megapixels

struct ImageHeader {
  std::string format;  // "jpeg", "png", "bmp"
  std::int64_t width = 0, height = 0;
};
// Reads the format and the dimensions from the file's header bytes.
ImageHeader InspectImage(const std::string& bytes, const std::string& where);

// Returns a BGR image (8 bits per channel).
cv::Mat ReadImage(const std::string& path);
cv::Mat DecodeImage(const std::string& bytes, const std::string& where);

}  // namespace fapbayes

#include "detect/image_io.hpp"

#include <algorithm>
#include <fstream>
#include <vector>


#include "codec/codec.hpp"
#include "core/error.hpp"
#include "core/text.hpp"

namespace fapbayes {

namespace {
std::uint32_t Be16(const std::string& b, std::size_t i) { return (static_cast<std::uint8_t>(b[i]) << 8) | static_cast<std::uint8_t>(b[i + 1]); }
std::uint32_t Be32(const std::string& b, std::size_t i) { return (Be16(b, i) << 16) | Be16(b, i + 2); }
std::int32_t Le32(const std::string& b, std::size_t i) {
  std::uint32_t v = 0;
  for (int k = 3; k >= 0; --k) v = (v << 8) | static_cast<std::uint8_t>(b[i + static_cast<std::size_t>(k)]);
  return static_cast<std::int32_t>(v);
}

ImageHeader JpegHeader(const std::string& b, const std::string& where) {
  std::size_t i = 2;
  while (i + 4 <= b.size()) {
    if (static_cast<std::uint8_t>(b[i]) != 0xFF) throw InputError(where, "corrupt JPEG: expected a marker at byte " + std::to_string(i));
    const std::uint8_t marker = static_cast<std::uint8_t>(b[i + 1]);
    if (marker == 0xFF) {
      ++i;
      continue;
    }
    if (marker == 0xD8 || marker == 0x01 || (marker >= 0xD0 && marker <= 0xD7)) {
      i += 2;
      continue;
    }
    const std::uint32_t length = Be16(b, i + 2);
    const bool sof = marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC;
    if (sof) {
      if (i + 9 > b.size()) break;
      return {"jpeg", Be16(b, i + 7), Be16(b, i + 5)};
    }
    if (marker == 0xDA || length < 2) break;  // scan data before any frame header
    i += 2 + length;
  }
  throw InputError(where, "truncated or corrupt JPEG: no frame header with the image size");
}
}  // namespace

ImageHeader InspectImage(const std::string& b, const std::string& where) {
  if (b.empty()) throw InputError(where, "empty file: expected an image (JPEG, PNG or BMP)");
  ImageHeader h;
  if (b.size() >= 3 && static_cast<std::uint8_t>(b[0]) == 0xFF && static_cast<std::uint8_t>(b[1]) == 0xD8 && static_cast<std::uint8_t>(b[2]) == 0xFF) {
    h = JpegHeader(b, where);
    // A whole JPEG ends with the end-of-image marker (FF D9), give or take padding.
    const std::size_t tail = b.size() > 1024 ? b.size() - 1024 : 0;
    bool eoi = false;
    for (std::size_t i = b.size() - 1; i > tail && !eoi; --i) eoi = static_cast<std::uint8_t>(b[i - 1]) == 0xFF && static_cast<std::uint8_t>(b[i]) == 0xD9;
    if (!eoi) throw InputError(where, "truncated JPEG: no end-of-image marker");
  } else if (b.size() >= 8 && b.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0) {
    if (b.size() < 24) throw InputError(where, "truncated PNG: no header");
    h = {"png", Be32(b, 16), Be32(b, 20)};
    if (b.size() < 12 || b.find("IEND", b.size() > 64 ? b.size() - 64 : 0) == std::string::npos) throw InputError(where, "truncated PNG: no IEND chunk");
  } else if (b.size() >= 2 && b[0] == 'B' && b[1] == 'M') {
    if (b.size() < 26) throw InputError(where, "truncated BMP: no header");
    h = {"bmp", std::abs(static_cast<std::int64_t>(Le32(b, 18))), std::abs(static_cast<std::int64_t>(Le32(b, 22)))};
  } else {
    throw InputError(where, "not an image: expected JPEG, PNG or BMP, found the bytes " + Quote(b.substr(0, 8)));
  }
  if (h.width <= 0 || h.height <= 0) throw InputError(where, "expected positive image dimensions, found " + std::to_string(h.width) + " x " + std::to_string(h.height));
  if (h.width * h.height > kMaxImagePixels) {
    throw InputError(where, "image of " + std::to_string(h.width) + " x " + std::to_string(h.height) + " pixels: more than the " +
                                std::to_string(kMaxImagePixels / 1000000) + " megapixels fapbayes reads");
  }
  return h;
}

cv::Mat DecodeImage(const std::string& bytes, const std::string& where) {
  const ImageHeader h = InspectImage(bytes, where);
  return DecodeColourImage(std::vector<unsigned char>(bytes.begin(), bytes.end()), h.format, where);
}

cv::Mat ReadImage(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot open the image (no such file?)");
  in.seekg(0, std::ios::end);
  const auto size = static_cast<std::int64_t>(in.tellg());
  if (size < 0) throw InputError(path, "cannot read the image (a directory?)");
  if (size > (std::int64_t{1} << 30)) throw InputError(path, "file of " + std::to_string(size >> 20) + " MiB: larger than the 1 GiB fapbayes reads as an image");
  in.seekg(0);
  std::string bytes(static_cast<std::size_t>(size), '\0');
  in.read(bytes.data(), size);
  if (!in) throw InputError(path, "read error");
  return DecodeImage(bytes, path);
}

}  // namespace fapbayes

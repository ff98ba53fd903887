// libfapbayes_codecs.so: OpenCV's imgcodecs behind three C entry points
// (see codec_module.hpp and ../codec.hpp for why this is a module).
#include "codec/module/codec_module.hpp"

#include <opencv2/imgcodecs.hpp>

extern "C" {

int fapbayes_codecs_abi() { return FAPBAYES_CODECS_ABI; }

bool fapbayes_codecs_encode_png(const cv::Mat* image, std::vector<unsigned char>* png, std::string* error) {
  try {
    if (cv::imencode(".png", *image, *png)) return true;
    *error = "OpenCV could not encode it";
  } catch (const cv::Exception& e) {
    *error = e.msg;
  }
  return false;
}

bool fapbayes_codecs_decode_colour(const std::vector<unsigned char>* bytes, cv::Mat* image, std::string* error) {
  try {
    *image = cv::imdecode(*bytes, cv::IMREAD_COLOR);  // applies the EXIF orientation
    if (!image->empty()) return true;
    *error = "corrupt?";
  } catch (const cv::Exception& e) {
    *error = e.msg;
  }
  return false;
}

}  // extern "C"

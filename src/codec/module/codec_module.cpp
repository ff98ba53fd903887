// libfapbayes_codecs.so: OpenCV's imgcodecs behind three C entry points
// (see codec_module.hpp and ../codec.hpp for why this is a module).
#include "codec/module/codec_module.hpp"

#include <csetjmp>
#include <cstdio>  // jpeglib.h needs FILE
#include <vector>

#include <jpeglib.h>
#include <opencv2/imgcodecs.hpp>

namespace {
// libjpeg reports damaged entropy data ("Corrupt JPEG data: 50 extraneous
// bytes before marker 0xd9", "Premature end of JPEG file") as warnings on
// stderr and decodes on; OpenCV's decoder gives no way to see them. So a
// JPEG is first decoded here with a message handler of our own, at 1/8 of
// its size (the entropy data is read whole; the cheap part skipped), and a
// warning or an error refuses it, saying libjpeg's message.
struct JpegMessages {
  jpeg_error_mgr manager;
  std::jmp_buf jump;
  int warnings = 0;
  char first[JMSG_LENGTH_MAX] = "";
};

void OnJpegMessage(j_common_ptr info, int level) {
  auto* m = reinterpret_cast<JpegMessages*>(info->err);
  if (level >= 0 || m->warnings++ > 0) return;  // trace messages, and warnings after the first
  info->err->format_message(info, m->first);
}

[[noreturn]] void OnJpegError(j_common_ptr info) {
  auto* m = reinterpret_cast<JpegMessages*>(info->err);
  info->err->format_message(info, m->first);
  std::longjmp(m->jump, 1);
}

// "" for a whole JPEG, else libjpeg's first warning or its error.
std::string JpegDamage(const std::vector<unsigned char>& bytes) {
  jpeg_decompress_struct info{};
  JpegMessages messages;
  info.err = jpeg_std_error(&messages.manager);
  messages.manager.emit_message = OnJpegMessage;
  messages.manager.error_exit = OnJpegError;
  std::vector<JSAMPLE> row;  // made before setjmp: a longjmp skips no constructor
  if (setjmp(messages.jump) != 0) {
    jpeg_destroy_decompress(&info);
    return messages.first;
  }
  jpeg_create_decompress(&info);
  jpeg_mem_src(&info, bytes.data(), static_cast<unsigned long>(bytes.size()));
  jpeg_read_header(&info, TRUE);
  info.scale_num = 1;
  info.scale_denom = 8;
  info.dct_method = JDCT_IFAST;
  info.do_fancy_upsampling = FALSE;
  jpeg_start_decompress(&info);
  row.resize(static_cast<std::size_t>(info.output_width) * static_cast<std::size_t>(info.output_components));
  JSAMPROW rows[1] = {row.data()};
  while (info.output_scanline < info.output_height) jpeg_read_scanlines(&info, rows, 1);
  jpeg_finish_decompress(&info);
  jpeg_destroy_decompress(&info);
  return messages.warnings > 0 ? messages.first : "";
}
}  // namespace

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
    if (bytes->size() >= 3 && (*bytes)[0] == 0xFF && (*bytes)[1] == 0xD8 && (*bytes)[2] == 0xFF) {
      const std::string damage = JpegDamage(*bytes);
      if (!damage.empty()) {
        *error = "damaged JPEG data (libjpeg: " + damage + ")";
        return false;
      }
    }
    *image = cv::imdecode(*bytes, cv::IMREAD_COLOR);  // applies the EXIF orientation
    if (!image->empty()) return true;
    *error = "corrupt?";
  } catch (const cv::Exception& e) {
    *error = e.msg;
  }
  return false;
}

}  // extern "C"

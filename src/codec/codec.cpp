#include "codec/codec.hpp"

#include <dlfcn.h>
#include <unistd.h>

#include <filesystem>
#include <cstdlib>
#include <mutex>
#include <optional>
#include <stdexcept>

#include "codec/module/codec_module.hpp"
#include "core/error.hpp"
#include "core/paths.hpp"

namespace fapbayes {

namespace {
constexpr const char* kModuleName = "libfapbayes_codecs.so";

struct Codecs {
  void* handle = nullptr;  // never closed: the module stays for the life of the process
  decltype(&fapbayes_codecs_encode_png) encode_png = nullptr;
  decltype(&fapbayes_codecs_decode_colour) decode_colour = nullptr;
};


Codecs Load() {
#ifdef FAPBAYES_CODECS_MODULE
  const char* compiled = FAPBAYES_CODECS_MODULE;
#else
  const char* compiled = nullptr;
#endif
  Codecs c;
  c.handle = OpenModule(kModuleName, "FAPBAYES_CODECS", compiled, "fapbayes_codecs_abi", FAPBAYES_CODECS_ABI, {"fapbayes_codecs_encode_png", "fapbayes_codecs_decode_colour"},
                        "the image codecs module");
  c.encode_png = reinterpret_cast<decltype(c.encode_png)>(::dlsym(c.handle, "fapbayes_codecs_encode_png"));
  c.decode_colour = reinterpret_cast<decltype(c.decode_colour)>(::dlsym(c.handle, "fapbayes_codecs_decode_colour"));
  return c;
}

}  // namespace

void* OpenModule(const std::string& file_name, const char* env, const char* compiled, const char* abi_symbol, int abi_version,
                 const std::vector<std::string>& symbols, const std::string& what) {
  std::vector<std::string> candidates;
  if (const char* given = std::getenv(env); given && *given) {
    candidates.push_back(given);  // only that one
  } else {
    const std::string exe_dir = ExecutableDirectory();
    if (!exe_dir.empty()) {
      candidates.push_back(exe_dir + "/" + file_name);
      candidates.push_back(exe_dir + "/../lib/fapbayes/" + file_name);  // installed (core/paths.hpp)
    }
    if (compiled && (candidates.empty() || candidates.front() != compiled)) candidates.push_back(compiled);
  }
  std::string tried;
  const auto failed = [&tried](const std::string& path, const std::string& why) { tried += (tried.empty() ? "" : ", ") + path + " (" + why + ")"; };
  for (const std::string& path : candidates) {
    if (!std::filesystem::exists(path)) {
      failed(path, "no such file");
      continue;
    }
    void* handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
      const char* why = ::dlerror();
      failed(path, why ? why : "dlopen failed");
      continue;
    }
    const auto abi = reinterpret_cast<int (*)()>(::dlsym(handle, abi_symbol));
    bool complete = abi && abi() == abi_version;
    for (const std::string& s : symbols) complete = complete && ::dlsym(handle, s.c_str()) != nullptr;
    if (!complete) {
      failed(path, "from another version of fapbayes");
      ::dlclose(handle);
      continue;
    }
    return handle;
  }
  throw std::runtime_error("cannot load " + what + " " + file_name + ": tried " + tried);
}

namespace {
// A mutex rather than std::call_once: a failed load throws, and libstdc++'s
// call_once with a throwing callable is unreliable on some targets (GCC bug
// 66146: the flag stays locked and the next caller hangs; not seen on x86-64
// with glibc, where the tests run).
const Codecs& Get() {
  static std::mutex mutex;
  static std::optional<Codecs> codecs;
  const std::lock_guard<std::mutex> lock(mutex);
  if (!codecs) codecs = Load();  // a failed load throws and is tried again next time
  return *codecs;
}
}  // namespace

std::vector<unsigned char> EncodePng(const cv::Mat& image, const std::string& where) {
  std::vector<unsigned char> png;
  std::string error;
  if (!Get().encode_png(&image, &png, &error)) throw InputError(where, "cannot encode the PNG image: " + error);
  return png;
}

cv::Mat DecodeColourImage(const std::vector<unsigned char>& bytes, const std::string& format, const std::string& where) {
  cv::Mat image;
  std::string error;
  if (!Get().decode_colour(&bytes, &image, &error)) {
    // OpenCV's own allocation failure (StsNoMem), said plainly.
    if (error.find("Insufficient memory") != std::string::npos) throw InputError(where, "out of memory decoding the " + format + " image");
    throw InputError(where, "cannot decode the " + format + " image: " + error);
  }
  return image;
}

}  // namespace fapbayes

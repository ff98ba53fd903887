// libFuzzer targets, one per parser; FUZZ_TARGET selects which. Bad input
// must end in an InputError (a clear message); anything else escaping, a
// crash, a hang, or a sanitizer report is a bug.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>

#include "core/error.hpp"
#include "landmarks/dataset.hpp"
#include "landmarks/landmark_io.hpp"
#include "measure/fap_table.hpp"
#include "model/model_io.hpp"
#include "synth/animation.hpp"
#include "synth/fap_file.hpp"

namespace {

// For the parsers that read files (manifests, FAP tables): the input in a
// file of this process's own.
std::string InFile(const std::string& data, const char* ext) {
  static const std::string path = "/tmp/fapbayes_fuzz_" + std::to_string(::getpid()) + ext;
  std::ofstream(path, std::ios::binary | std::ios::trunc) << data;
  return path;
}

void Run(const std::string& data) {
  using namespace fapbayes;
  const std::string where = "fuzz";
#if FUZZ_TARGET == 1
  ParseCkplus(data, where);
#elif FUZZ_TARGET == 2
  ParsePts(data, where);
#elif FUZZ_TARGET == 3
  ParseOpenFaceCsv(data, where);
#elif FUZZ_TARGET == 4
  ParseImglabXml(data, where);
#elif FUZZ_TARGET == 5
  const LandmarkSet s = ParseFpFile(data, where);
  ParseFpFile(FormatFpFile(s), where);  // what it writes reads back
#elif FUZZ_TARGET == 6
  auto reader = DatasetReader::Open(InFile(data, ".csv"));
  SampleRef ref;
  for (int k = 0; k < 100000; ++k) {
    try {
      if (!reader->Next(ref)) break;
    } catch (const InputError&) {
    }
  }
#elif FUZZ_TARGET == 7
  const Model m = ParseModel(data, where);
  ParseModel(FormatModel(m), where);
#elif FUZZ_TARGET == 8
  const FapAnimation a = ParseFapFile(data, where);
  ParseFapFile(FormatFapFile(a), where);
#elif FUZZ_TARGET == 9
  ParseScript(data, where);
#elif FUZZ_TARGET == 10
  FapTableReader reader(InFile(data, ".faps.csv"));
  FapRow row;
  for (int k = 0; k < 100000; ++k) {
    try {
      if (!reader.Next(row)) break;
    } catch (const InputError&) {
    }
  }
#elif FUZZ_TARGET == 11
  ParseLandmarks(data, where);  // format recognition, then any parser
#else
#error "FUZZ_TARGET must be 1-11"
#endif
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    Run(std::string(reinterpret_cast<const char*>(data), size));
  } catch (const fapbayes::InputError&) {
    // expected for bad input
  }
  return 0;
}

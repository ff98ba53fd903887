#include "synth/neutral_face.hpp"

#include <filesystem>

#include "core/error.hpp"
#include "core/text.hpp"
#include "landmarks/landmark_io.hpp"
#include "mpeg4/ibug68.hpp"

#ifndef FAPBAYES_DATA_DIR
#define FAPBAYES_DATA_DIR "data"
#endif

namespace fapbayes {

NeutralFace ParseNeutralFace(std::string_view text, const std::string& where) {
  NeutralFace face;
  face.mean.resize(2, kNumIbugPoints);
  face.sd.resize(2, kNumIbugPoints);
  std::vector<bool> seen(kNumIbugPoints, false);
  bool header = false;
  int count = 0;
  std::size_t line_no = 0;
  for (std::string_view line : SplitLines(text)) {
    ++line_no;
    const Location at{where, line_no};
    const std::string_view t = Trim(line);
    if (t.empty()) continue;
    if (t.front() == '#') {
      face.provenance += std::string(Trim(t.substr(1))) + "\n";
      continue;
    }
    const auto f = SplitCsvLine(t, at);
    if (!header) {
      if (f != std::vector<std::string>{"point", "x", "y", "sd_x", "sd_y"}) Fail(at, "expected the header point,x,y,sd_x,sd_y, found " + Quote(t));
      header = true;
      continue;
    }
    if (f.size() != 5) Fail(at, "expected 5 fields (point,x,y,sd_x,sd_y), found " + std::to_string(f.size()));
    const long long k = ParseInteger(f[0], at, "a point index 0-67");
    if (k < 0 || k >= kNumIbugPoints) Fail(at, "expected a point index 0-67, found " + Quote(f[0]));
    if (seen[static_cast<std::size_t>(k)]) Fail(at, "point " + std::to_string(k) + " given twice");
    seen[static_cast<std::size_t>(k)] = true;
    face.mean(0, k) = ParseDouble(f[1], at, "x");
    face.mean(1, k) = ParseDouble(f[2], at, "y");
    face.sd(0, k) = ParseDouble(f[3], at, "sd_x");
    face.sd(1, k) = ParseDouble(f[4], at, "sd_y");
    if (face.sd(0, k) < 0 || face.sd(1, k) < 0) Fail(at, "expected standard deviations >= 0, found " + Quote(f[3] + "," + f[4]));
    ++count;
  }
  if (count != kNumIbugPoints) throw InputError(where, line_no, "expected 68 points, found " + std::to_string(count));
  return face;
}

NeutralFace ReadNeutralFace(const std::string& path) { return ParseNeutralFace(ReadTextFile(path), path); }

std::string FormatNeutralFace(const NeutralFace& face) {
  std::string out;
  for (std::string_view line : SplitLines(face.provenance)) out += "# " + std::string(line) + "\n";
  out += "point,x,y,sd_x,sd_y\n";
  for (int k = 0; k < kNumIbugPoints; ++k) {
    out += std::to_string(k) + "," + FormatNumber(face.mean(0, k)) + "," + FormatNumber(face.mean(1, k)) + "," +
           FormatNumber(face.sd(0, k)) + "," + FormatNumber(face.sd(1, k)) + "\n";
  }
  return out;
}

std::string DefaultNeutralFacePath() { return (std::filesystem::path(FAPBAYES_DATA_DIR) / "neutral-face.csv").string(); }

}  // namespace fapbayes

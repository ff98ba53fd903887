#include "synth/fap_file.hpp"

#include <sstream>

#include <cmath>

#include "core/error.hpp"
#include "core/text.hpp"

namespace fapbayes {

FapAnimation ParseFapFile(const std::string& text, const std::string& where) {
  const auto lines = SplitLines(text);
  std::size_t i = 0;
  const auto next = [&](const std::string& expected) -> std::pair<std::vector<std::string_view>, std::size_t> {
    while (i < lines.size()) {
      const std::string_view t = Trim(lines[i++]);
      if (t.empty() || t.front() == '#') continue;
      return {SplitWhitespace(t), i};
    }
    throw InputError(where, lines.size(), "expected " + expected + ", found the end of the file (truncated?)");
  };
  FapAnimation a;
  const auto [header, hline] = next("the header \"2.1 <name> <fps> <frames>\"");
  if (header.size() != 4) Fail({where, hline}, "expected the header \"<version> <name> <fps> <frames>\" (4 fields), found " + Counted(header.size(), "field"));
  a.version = std::string(header[0]);
  ParseDouble(header[0], {where, hline}, "a version number such as 2.1");
  a.name = std::string(header[1]);
  a.fps = ParseDouble(header[2], {where, hline}, "a frame rate");
  if (!(a.fps > 0 && a.fps <= 1000)) Fail({where, hline}, "expected a frame rate in (0, 1000], found " + Quote(header[2]));
  const long long count = ParseInteger(header[3], {where, hline}, "a frame count");
  if (count < 0 || count > 10'000'000) Fail({where, hline}, "expected a frame count from 0 to 10000000, found " + Quote(header[3]));
  a.frames.reserve(static_cast<std::size_t>(std::min(count, 100000LL)));
  long long previous = -1;
  for (long long k = 0; k < count; ++k) {
    const auto [mask, mline] = next("the mask line of frame " + std::to_string(k + 1) + " of " + std::to_string(count));
    if (mask.size() != 68) Fail({where, mline}, "expected a mask of 68 flags, found " + std::to_string(mask.size()));
    FapFrame f;
    std::size_t tokens = 1;
    for (std::size_t j = 0; j < 68; ++j) {
      if (mask[j] != "0" && mask[j] != "1") Fail({where, mline}, "expected mask flags 0 or 1, found " + Quote(mask[j]) + " for FAP " + std::to_string(j + 1));
      f.mask[j] = mask[j] == "1";
      if (f.mask[j]) tokens += j == 0 ? 4 : j == 1 ? 6 : 1;
    }
    const auto [values, vline] = next("the value line of frame " + std::to_string(k + 1));
    if (values.size() != tokens) {
      Fail({where, vline}, "expected " + std::to_string(tokens) + " values (the frame number and the masked FAPs), found " + std::to_string(values.size()));
    }
    const Location at{where, vline};
    f.number = ParseInteger(values[0], at, "a frame number");
    if (f.number <= previous) Fail(at, "frame number " + std::to_string(f.number) + " out of order (after " + std::to_string(previous) + ")");
    if (f.number >= count) Fail(at, "frame number " + std::to_string(f.number) + " beyond the header's " + std::to_string(count) + " frames");
    previous = f.number;
    std::size_t t = 1;
    for (std::size_t j = 0; j < 68; ++j) {
      if (!f.mask[j]) continue;
      const std::string what = "a value of FAP " + std::to_string(j + 1);
      if (j == 0) {
        for (double& v : f.viseme) v = ParseDouble(values[t++], at, what);
        f.values[0] = f.viseme[0];
      } else if (j == 1) {
        for (double& v : f.expression) v = ParseDouble(values[t++], at, what);
        f.values[1] = f.expression[0];
      } else {
        f.values[j] = ParseDouble(values[t++], at, what);
      }
    }
    a.frames.push_back(f);
  }
  while (i < lines.size()) {
    const std::string_view t = Trim(lines[i++]);
    if (!t.empty() && t.front() != '#') Fail({where, i}, "expected the end of the file after " + std::to_string(count) + " frames, found more");
  }
  return a;
}

FapAnimation ReadFapFile(const std::string& path) { return ParseFapFile(ReadTextFile(path, std::size_t{512} << 20), path); }

void WriteFapFile(std::ostream& out, const std::string& version, const std::string& given_name, double fps, std::size_t frames,
                  const std::function<FapFrame(std::size_t)>& frame) {
  std::string name = given_name.empty() ? "fapbayes" : given_name;
  for (char& c : name) {
    if (c == ' ' || c == '\t' || c == '\n' || c == '\r') c = '_';
  }
  out << version << " " << name << " " << FormatNumber(fps) << " " << frames << "\n";
  std::string line;
  for (std::size_t i = 0; i < frames; ++i) {
    const FapFrame f = frame(i);
    line.clear();
    for (std::size_t j = 0; j < 68; ++j) line += (j ? " " : "") + std::string(f.mask[j] ? "1" : "0");
    line += "\n" + std::to_string(f.number);
    for (std::size_t j = 0; j < 68; ++j) {
      if (!f.mask[j]) continue;
      if (j == 0) {
        for (double v : f.viseme) line += " " + std::to_string(std::llround(v));
      } else if (j == 1) {
        for (double v : f.expression) line += " " + std::to_string(std::llround(v));
      } else {
        line += " " + std::to_string(std::llround(f.values[j]));
      }
    }
    out << line << "\n";
  }
}

std::string FormatFapFile(const FapAnimation& a) {
  std::ostringstream out;
  WriteFapFile(out, a.version, a.name, a.fps, a.frames.size(), [&](std::size_t i) { return a.frames[i]; });
  return out.str();
}

}  // namespace fapbayes

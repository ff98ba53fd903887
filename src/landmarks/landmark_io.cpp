#include "landmarks/landmark_io.hpp"

#include <algorithm>

#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "core/error.hpp"
#include "core/text.hpp"
#include "mpeg4/ibug68.hpp"

namespace fapbayes {

std::string_view Name(LandmarkFormat f) {
  switch (f) {
    case LandmarkFormat::kCkplus: return "ckplus";
    case LandmarkFormat::kPts: return "pts";
    case LandmarkFormat::kOpenFaceCsv: return "openface-csv";
    case LandmarkFormat::kImglabXml: return "imglab-xml";
    case LandmarkFormat::kFpFile: return "fp";
  }
  return "?";
}

namespace {
bool LooksLikeFpId(std::string_view token) {
  const auto dot = token.find('.');
  if (dot == std::string_view::npos || dot == 0 || dot + 1 == token.size()) return false;
  for (std::size_t i = 0; i < token.size(); ++i) {
    if (i != dot && (token[i] < '0' || token[i] > '9')) return false;
  }
  return true;
}
}  // namespace

LandmarkFormat DetectLandmarkFormat(std::string_view text, const std::string& where) {
  std::size_t line_no = 0;
  bool commented = false;
  for (std::string_view line : SplitLines(text)) {
    ++line_no;
    std::string_view t = Trim(line);
    if (t.empty()) continue;
    if (t.size() >= 3 && static_cast<unsigned char>(t[0]) == 0xEF && static_cast<unsigned char>(t[1]) == 0xBB &&
        static_cast<unsigned char>(t[2]) == 0xBF) {
      t.remove_prefix(3);  // UTF-8 byte-order mark
    }
    if (StartsWith(t, "<")) return LandmarkFormat::kImglabXml;
    // Only FP files have comments; the first line after them says the rest
    // (a CSV with comments, such as data/neutral-face.csv, is no FP file).
    if (t.front() == '#') {
      commented = true;
      continue;
    }
    if (StartsWith(t, "version:") || StartsWith(t, "n_points:")) return LandmarkFormat::kPts;  // the .pts parser names a missing version line
    if (t.find(',') != std::string_view::npos) {
      for (const auto& field : SplitCsvLine(t, {where, line_no})) {
        if (field == "x_0") return LandmarkFormat::kOpenFaceCsv;
      }
      Fail({where, line_no}, "unrecognised landmark file: a CSV whose header has no x_0..x_67 columns (so not an OpenFace landmark CSV), found " + Quote(t));
    }
    if (commented) return LandmarkFormat::kFpFile;
    const auto tokens = SplitWhitespace(t);
    if (tokens.size() == 2) return LandmarkFormat::kCkplus;
    if ((tokens.size() == 3 || tokens.size() == 4) && LooksLikeFpId(tokens[0])) return LandmarkFormat::kFpFile;
    Fail({where, line_no},
         "unrecognised landmark file: expected CK+ \"x y\" lines, a .pts header, an OpenFace CSV header, imglab XML or "
         "MPEG-4 \"<group>.<index> x y\" lines, found " + Quote(t));
  }
  if (commented) return LandmarkFormat::kFpFile;  // comments only: the FP parser says what is missing
  throw InputError(where, "empty file: expected landmarks");
}

namespace {
Eigen::Vector2d ParsePoint(const std::vector<std::string_view>& tokens, const Location& at) {
  return {ParseDouble(tokens[0], at, "an x coordinate"), ParseDouble(tokens[1], at, "a y coordinate")};
}

std::string JoinTokens(const std::vector<std::string_view>& tokens) {
  std::string out;
  for (auto t : tokens) out += (out.empty() ? "" : " ") + std::string(t);
  return out;
}
}  // namespace

LandmarkSet ParseCkplus(std::string_view text, const std::string& where) {
  LandmarkSet set;
  set.source = where;
  set.points.resize(2, kNumIbugPoints);
  int count = 0;
  std::size_t line_no = 0, last_line = 0, start = 0;
  while (start < text.size()) {  // the hot path of every CK+ tree: no allocation per line
    std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view line = text.substr(start, end - start);
    start = end + 1;
    ++line_no;
    std::string_view tokens[3];
    const std::size_t n = SplitWhitespace(line, tokens, 3);
    if (n == 0) continue;
    const Location at{where, line_no};
    if (n != 2) Fail(at, "expected 2 numbers (x y), found " + Counted(SplitWhitespace(line).size(), "field") + ": " + Quote(JoinTokens(SplitWhitespace(line))));
    if (count == kNumIbugPoints) Fail(at, "expected 68 points, found more");
    set.points(0, count) = ParseDouble(tokens[0], at, "an x coordinate");
    set.points(1, count) = ParseDouble(tokens[1], at, "a y coordinate");
    ++count;
    last_line = line_no;
  }
  if (count != kNumIbugPoints) {
    throw InputError(where, last_line, "expected 68 points, found " + std::to_string(count) + " (truncated file?)");
  }
  return set;
}

LandmarkSet ParsePts(std::string_view text, const std::string& where) {
  const auto lines = SplitLines(text);
  std::size_t i = 0;
  auto next = [&](std::string_view expected) -> std::pair<std::string_view, std::size_t> {
    while (i < lines.size() && Trim(lines[i]).empty()) ++i;
    if (i == lines.size()) throw InputError(where, lines.size(), "expected " + std::string(expected) + ", found the end of the file (truncated?)");
    ++i;
    return {Trim(lines[i - 1]), i};
  };
  auto [version, vline] = next("\"version: 1\"");
  const auto vt = SplitWhitespace(version);
  if (vt.size() != 2 || vt[0] != "version:") {
    Fail({where, vline}, "expected \"version: 1\"" + std::string(StartsWith(version, "n_points:") ? " (a .pts file starts with it, before n_points)" : "") + ", found " + Quote(version));
  }
  ParseDouble(vt[1], {where, vline}, "a version number");
  auto [count_line, cline] = next("\"n_points: 68\"");
  const auto ct = SplitWhitespace(count_line);
  if (ct.size() != 2 || ct[0] != "n_points:") Fail({where, cline}, "expected \"n_points: 68\", found " + Quote(count_line));
  const long long n = ParseInteger(ct[1], {where, cline}, "a point count");
  if (n != kNumIbugPoints) Fail({where, cline}, "expected n_points: 68, found " + std::to_string(n));
  auto [open, oline] = next("\"{\"");
  if (open != "{") Fail({where, oline}, "expected \"{\", found " + Quote(open));
  LandmarkSet set;
  set.source = where;
  set.points.resize(2, kNumIbugPoints);
  for (int k = 0; k < kNumIbugPoints; ++k) {
    auto [line, lno] = next("point " + std::to_string(k + 1) + " of 68");
    if (line == "}") Fail({where, lno}, "expected 68 points, found " + std::to_string(k) + " before \"}\"");
    const auto tokens = SplitWhitespace(line);
    // A bad last line of a file that never closes its "{" is a cut file.
    const bool last = lno == lines.size() || std::all_of(lines.begin() + static_cast<std::ptrdiff_t>(lno), lines.end(), [](std::string_view l) { return Trim(l).empty(); });
    const std::string cut = last ? " (the file ends there without \"}\": truncated?)" : "";
    if (tokens.size() != 2) Fail({where, lno}, "expected 2 numbers (x y), found " + Quote(line) + cut);
    try {
      set.points.col(k) = ParsePoint(tokens, {where, lno});
    } catch (const InputError& e) {
      if (!last) throw;
      throw InputError(where, lno, e.message() + cut);
    }
  }
  auto [close, eline] = next("\"}\"");
  if (close != "}") Fail({where, eline}, "expected \"}\" after 68 points, found " + Quote(close));
  while (i < lines.size()) {
    if (!Trim(lines[i]).empty()) Fail({where, i + 1}, "expected the end of the file after \"}\", found " + Quote(lines[i]));
    ++i;
  }
  return set;
}

namespace {
// One pass over an OpenFace data line: the needed fields (role[c] >= 0)
// parsed where they are into values[role[c]]. False for anything unusual
// (a quote, an empty or non-numeric needed field, a count other than the
// header's): the caller then splits the line the general way, which names
// the problem.
bool FastOpenFaceRow(std::string_view line, const std::vector<int>& role, double* values) {
  const char* p = line.data();
  const char* const end = p + line.size();
  for (std::size_t c = 0;; ++c) {
    if (c >= role.size()) return false;
    if (role[c] >= 0) {
      while (p < end && (*p == ' ' || *p == '\t')) ++p;
      double v = 0;
      std::errc ec{};
      const char* const q = FromCharsDouble(p, end, v, ec);
      if (ec != std::errc() || q == p || !std::isfinite(v)) return false;
      values[role[c]] = v;
      p = q;
      while (p < end && (*p == ' ' || *p == '\t' || *p == '\r')) ++p;
      if (p < end && *p != ',') return false;
    } else {
      const void* comma = std::memchr(p, ',', static_cast<std::size_t>(end - p));
      const char* field_end = comma ? static_cast<const char*>(comma) : end;
      if (std::memchr(p, '"', static_cast<std::size_t>(field_end - p))) return false;
      p = field_end;
    }
    if (p == end) return c + 1 == role.size();
    ++p;  // the comma
  }
}
}  // namespace

namespace {

// Roles of the columns in the one-pass parse: 0..67 x, 68..135 y, then frame, face_id, timestamp, confidence, success.
constexpr int kMeta = 2 * kNumIbugPoints;
enum Meta { kFrame, kFaceId, kTimestamp, kConfidence, kSuccess, kNumMeta };

// Where each column of an OpenFace header is (-1: absent).
struct OpenFaceColumns {
  std::size_t count = 0;  // fields per row
  std::vector<int> x, y;  // per point
  int meta[kNumMeta] = {-1, -1, -1, -1, -1};
  std::vector<int> role;       // per column (see kMeta), -1 for the others
  std::vector<std::string> names;  // x_0..x_67, y_0..y_67, for messages
};

OpenFaceColumns ReadOpenFaceHeader(const std::vector<std::string>& header, const Location& at) {
  OpenFaceColumns c;
  c.count = header.size();
  c.x.assign(kNumIbugPoints, -1);
  c.y.assign(kNumIbugPoints, -1);
  static const char* const meta_names[kNumMeta] = {"frame", "face_id", "timestamp", "confidence", "success"};
  for (std::size_t k = 0; k < header.size(); ++k) {
    const std::string& name = header[k];
    for (int m = 0; m < kNumMeta; ++m) {
      if (name == meta_names[m]) c.meta[m] = static_cast<int>(k);
    }
    if (name.size() > 2 && (name[0] == 'x' || name[0] == 'y') && name[1] == '_') {
      int point = -1;
      const auto [p, ec] = std::from_chars(name.data() + 2, name.data() + name.size(), point);
      if (ec == std::errc() && p == name.data() + name.size() && point >= 0 && point < kNumIbugPoints) {
        (name[0] == 'x' ? c.x : c.y)[static_cast<std::size_t>(point)] = static_cast<int>(k);
      }
    }
  }
  std::string missing;
  for (int k = 0; k < kNumIbugPoints; ++k) {
    if (c.x[k] < 0) missing += " x_" + std::to_string(k);
    if (c.y[k] < 0) missing += " y_" + std::to_string(k);
    if (missing.size() > 60) break;
  }
  if (!missing.empty()) Fail(at, "expected OpenFace columns x_0..x_67 and y_0..y_67, missing:" + missing);
  for (int k = 0; k < kNumIbugPoints; ++k) c.names.push_back("x_" + std::to_string(k));
  for (int k = 0; k < kNumIbugPoints; ++k) c.names.push_back("y_" + std::to_string(k));
  c.role.assign(header.size(), -1);
  for (int k = 0; k < kNumIbugPoints; ++k) {
    c.role[static_cast<std::size_t>(c.x[k])] = k;
    c.role[static_cast<std::size_t>(c.y[k])] = kNumIbugPoints + k;
  }
  for (int m = 0; m < kNumMeta; ++m) {
    if (c.meta[m] >= 0) c.role[static_cast<std::size_t>(c.meta[m])] = kMeta + m;
  }
  return c;
}

// A row the one-pass parse refused, split the general way into `values`
// (see kMeta; coordinates only for a row with a face), or the error naming the field.
void ParseOpenFaceRow(std::string_view line, const Location& at, const OpenFaceColumns& c, double* values) {
  std::vector<std::string> quoted;
  std::vector<std::string_view> fields;
  // The fields as views of the line (OpenFace writes no quotes; a line with one is split the general way).
  if (line.find('"') != std::string_view::npos) {
    quoted = SplitCsvLine(line, at);
    for (const std::string& q : quoted) fields.emplace_back(q);
  } else {
    std::string_view rest = line;
    while (true) {
      const auto comma = rest.find(',');
      fields.push_back(Trim(rest.substr(0, comma)));
      if (comma == std::string_view::npos) break;
      rest.remove_prefix(comma + 1);
    }
  }
  if (fields.size() != c.count) Fail(at, "expected " + std::to_string(c.count) + " fields as in the header, found " + std::to_string(fields.size()));
  const auto optional = [&](int col, const char* what) {
    if (col < 0) return std::nan("");
    const std::string_view f = fields[static_cast<std::size_t>(col)];
    return f.empty() ? std::nan("") : ParseDouble(f, at, what);
  };
  values[kMeta + kFrame] = optional(c.meta[kFrame], "a frame number");
  values[kMeta + kFaceId] = optional(c.meta[kFaceId], "a face id");
  values[kMeta + kTimestamp] = optional(c.meta[kTimestamp], "a timestamp (seconds)");
  values[kMeta + kConfidence] = optional(c.meta[kConfidence], "a confidence");
  const int success = c.meta[kSuccess];
  if (success >= 0) values[kMeta + kSuccess] = ParseDouble(fields[static_cast<std::size_t>(success)], at, "a success flag (0 or 1)");
  if (success >= 0 && values[kMeta + kSuccess] == 0.0) return;
  for (int k = 0; k < kNumIbugPoints; ++k) {
    values[k] = ParseDouble(fields[static_cast<std::size_t>(c.x[k])], at, c.names[static_cast<std::size_t>(k)]);
    values[kNumIbugPoints + k] = ParseDouble(fields[static_cast<std::size_t>(c.y[k])], at, c.names[static_cast<std::size_t>(kNumIbugPoints + k)]);
  }
}

// One data row (line r, 0-based) from `values` (see kMeta) into the file: its OpenFaceRow, and its landmarks when it has a face.
void AddOpenFaceRow(const double* values, const OpenFaceColumns& c, const std::string& where, std::size_t r, LandmarkFile& file) {
  OpenFaceRow info;
  const auto meta = [&](int m) { return c.meta[m] >= 0 ? values[kMeta + m] : std::nan(""); };
  info.frame = meta(kFrame);
  info.face_id = meta(kFaceId);
  // Frame numbers and face ids are whole numbers that fit (a 1e30 would wrap to a negative one).
  const auto whole = [&](double v, double max, const char* what) {
    if (std::isnan(v) || (v >= 0 && v <= max && v == std::floor(v))) return;
    throw InputError(where, r + 1, std::string("expected ") + what + " (a whole number from 0 to " + FormatNumber(max) + "), found " + FormatNumber(v));
  };
  whole(info.frame, 1e15, "a frame number");
  whole(info.face_id, 2147483647.0, "a face_id");
  info.timestamp = meta(kTimestamp);
  info.confidence = meta(kConfidence);
  info.success = !(c.meta[kSuccess] >= 0 && values[kMeta + kSuccess] == 0.0);
  if (!info.success) {
    ++file.skipped;
    file.rows.push_back(info);
    return;
  }
  info.set = static_cast<int>(file.sets.size());
  file.rows.push_back(info);
  LandmarkSet set;
  set.source = where + ":" + std::to_string(r + 1);
  set.points.resize(2, kNumIbugPoints);
  for (int k = 0; k < kNumIbugPoints; ++k) {
    set.points(0, k) = values[k];
    set.points(1, k) = values[kNumIbugPoints + k];
  }
  file.sets.push_back(std::move(set));
}

}  // namespace

LandmarkFile ParseOpenFaceCsv(std::string_view text, const std::string& where) {
  LandmarkFile file{LandmarkFormat::kOpenFaceCsv, {}, 0, {}};
  const auto lines = SplitLines(text);
  std::size_t h = 0;
  while (h < lines.size() && Trim(lines[h]).empty()) ++h;
  if (h == lines.size()) throw InputError(where, "empty file: expected an OpenFace CSV header");
  const OpenFaceColumns columns = ReadOpenFaceHeader(SplitCsvLine(lines[h], {where, h + 1}), {where, h + 1});
  double values[kMeta + kNumMeta];
  for (std::size_t r = h + 1; r < lines.size(); ++r) {
    if (Trim(lines[r]).empty()) continue;
    if (!FastOpenFaceRow(lines[r], columns.role, values)) ParseOpenFaceRow(lines[r], {where, r + 1}, columns, values);
    AddOpenFaceRow(values, columns, where, r, file);
  }
  return file;
}

LandmarkSet ParseFpFile(std::string_view text, const std::string& where) {
  LandmarkSet set;
  set.scheme = LandmarkScheme::kMpeg4Fp;
  set.source = where;
  std::vector<Eigen::Vector2d> points;
  std::vector<std::size_t> line_of;
  std::size_t line_no = 0;
  for (std::string_view line : SplitLines(text)) {
    ++line_no;
    const auto hash = line.find('#');
    if (hash != std::string_view::npos) line = line.substr(0, hash);
    const auto tokens = SplitWhitespace(line);
    if (tokens.empty()) continue;
    const Location at{where, line_no};
    if (tokens.size() < 3 || tokens.size() > 4) {
      Fail(at, "expected \"<group>.<index> x y [z]\", found " + Counted(tokens.size(), "field") + ": " + Quote(JoinTokens(tokens)));
    }
    if (!LooksLikeFpId(tokens[0])) Fail(at, "expected a feature point such as 3.5, found " + Quote(tokens[0]));
    const auto dot = tokens[0].find('.');
    const FpId fp{static_cast<int>(ParseInteger(tokens[0].substr(0, dot), at)), static_cast<int>(ParseInteger(tokens[0].substr(dot + 1), at))};
    if (!IsDefinedFp(fp)) Fail(at, "expected an MPEG-4 feature point (groups 2-11), found " + Quote(tokens[0]));
    for (std::size_t j = 0; j < set.fps.size(); ++j) {
      if (set.fps[j] == fp) Fail(at, "feature point " + ToString(fp) + " given twice (first on line " + std::to_string(line_of[j]) + ")");
    }
    points.push_back(ParsePoint({tokens[1], tokens[2]}, at));
    if (tokens.size() == 4) ParseDouble(tokens[3], at, "a z coordinate");
    set.fps.push_back(fp);
    line_of.push_back(line_no);
  }
  if (points.empty()) throw InputError(where, "expected feature points, found none");
  set.points.resize(2, static_cast<Eigen::Index>(points.size()));
  for (std::size_t j = 0; j < points.size(); ++j) set.points.col(static_cast<Eigen::Index>(j)) = points[j];
  return set;
}

namespace {
// Coordinates far beyond any image (or infinite) are errors naming the point: their arithmetic would overflow later.
LandmarkFile CheckedMagnitudes(LandmarkFile file, const std::string& where) {
  for (std::size_t s = 0; s < file.sets.size(); ++s) {
    const auto& p = file.sets[s].points;
    for (Eigen::Index c = 0; c < p.cols(); ++c) {
      for (Eigen::Index r = 0; r < p.rows(); ++r) {
        const double v = p(r, c);
        if (std::isnan(v) || std::abs(v) <= kMaxLandmarkCoordinate) continue;
        throw InputError(where, "point " + std::to_string(c + 1) + (file.sets.size() > 1 ? " of set " + std::to_string(s + 1) : std::string()) +
                                    ": expected coordinates within +-" + FormatNumber(kMaxLandmarkCoordinate) + " pixels, found " + FormatNumber(v));
      }
    }
  }
  return file;
}

LandmarkFile ParseAnyLandmarks(std::string_view text, const std::string& where) {
  const LandmarkFormat format = DetectLandmarkFormat(text, where);
  switch (format) {
    case LandmarkFormat::kCkplus: return {format, {ParseCkplus(text, where)}, 0, {}};
    case LandmarkFormat::kPts: return {format, {ParsePts(text, where)}, 0, {}};
    case LandmarkFormat::kFpFile: return {format, {ParseFpFile(text, where)}, 0, {}};
    case LandmarkFormat::kOpenFaceCsv: return ParseOpenFaceCsv(text, where);
    case LandmarkFormat::kImglabXml: return ParseImglabXml(text, where);
  }
  throw InputError(where, "unrecognised landmark file");
}
}  // namespace

LandmarkFile ParseLandmarks(std::string_view text, const std::string& where) { return CheckedMagnitudes(ParseAnyLandmarks(text, where), where); }

LandmarkFile ReadLandmarkFile(const std::string& path) {
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (!ec && std::filesystem::is_regular_file(path, ec) && size > kStreamedCsvBytes) {
    // An OpenFace CSV (its header names x_0 on the first line) is read line by line; only it may pass kWholeFileBytes.
    std::ifstream in(path, std::ios::binary);
    std::string start(4096, '\0');
    in.read(start.data(), static_cast<std::streamsize>(start.size()));
    start.resize(static_cast<std::size_t>(in.gcount()));
    const std::string_view first = std::string_view(start).substr(0, start.find('\n'));
    if (first.find("x_0") != std::string_view::npos) return ReadOpenFaceCsvFile(path);
    if (size > kWholeFileBytes) {
      throw InputError(path, "file is larger than " + std::to_string(kWholeFileBytes >> 20) +
                                 " MiB; expected a small text file (only an OpenFace CSV may be larger, and this one's first line is no OpenFace header)");
    }
  }
  return ParseLandmarks(ReadTextFile(path, kWholeFileBytes), path);
}

LandmarkFile ReadOpenFaceCsvFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, std::string("cannot open: ") + std::strerror(errno));
  LineReader lines(in, path);
  std::string_view line;
  while (lines.Next(line) && Trim(line).empty()) {
  }
  if (Trim(line).empty()) throw InputError(path, "empty file: expected an OpenFace CSV header");
  const Location header_at{path, lines.line_number()};
  if (line.find("x_0") == std::string_view::npos) {
    Fail(header_at, "a file this large (over " + std::to_string(kWholeFileBytes >> 20) + " MiB) can only be an OpenFace CSV, and its first line is no OpenFace header");
  }
  const OpenFaceColumns columns = ReadOpenFaceHeader(SplitCsvLine(line, header_at), header_at);
  LandmarkFile file{LandmarkFormat::kOpenFaceCsv, {}, 0, {}};
  double values[kMeta + kNumMeta];
  while (lines.Next(line)) {
    if (Trim(line).empty()) continue;
    if (!FastOpenFaceRow(line, columns.role, values)) ParseOpenFaceRow(line, {path, lines.line_number()}, columns, values);
    AddOpenFaceRow(values, columns, path, lines.line_number() - 1, file);
  }
  if (in.bad()) throw InputError(path, std::string("read error: ") + std::strerror(errno));
  return CheckedMagnitudes(std::move(file), path);
}


bool IsImagePath(const std::string& path) {
  const auto dot = path.rfind('.');
  if (dot == std::string::npos) return false;
  const std::string ext = ToLower(std::string_view(path).substr(dot + 1));
  return ext == "jpg" || ext == "jpeg" || ext == "png" || ext == "bmp";
}

LandmarkSet ReadOneLandmarkSet(const std::string& spec, const ImageLandmarker& images) {
  if (IsImagePath(spec)) {
    if (!images) throw InputError(spec, "a photograph: landmarks from images need the detection stage, and none was given here");
    return images(spec);
  }
  std::string path = spec;
  long long index = 0;  // 0: no #k given
  const auto hash = spec.rfind('#');
  if (hash != std::string::npos && hash + 1 < spec.size() && spec.find_first_not_of("0123456789", hash + 1) == std::string::npos) {
    path = spec.substr(0, hash);
    index = ParseInteger(std::string_view(spec).substr(hash + 1), {spec, 0}, "a set number after '#'");
    if (index == 0) throw InputError(path, "expected a set number from 1 after '#', found #0");
  }
  LandmarkFile file = ReadLandmarkFile(path);
  const auto n = static_cast<long long>(file.sets.size());
  if (index == 0) {
    if (n == 1) return std::move(file.sets.front());
    throw InputError(path, "expected one landmark set, found " + std::to_string(n) +
                               (n > 1 ? " (choose one with " + path + "#k, k from 1 to " + std::to_string(n) + ")" : ""));
  }
  if (index < 1 || index > n) {
    throw InputError(path, "expected a set number from 1 to " + std::to_string(n) + ", found #" + std::to_string(index));
  }
  LandmarkSet set = std::move(file.sets[static_cast<std::size_t>(index - 1)]);
  if (set.source == path) set.source = spec;
  return set;
}

namespace {
void Require68(const LandmarkSet& set, std::string_view format) {
  if (set.scheme != LandmarkScheme::kIbug68 || set.size() != kNumIbugPoints) {
    throw InputError(set.source, std::string(format) + " needs 68 points, the set has " + std::to_string(set.size()) +
                                     (set.scheme == LandmarkScheme::kMpeg4Fp ? " MPEG-4 feature points" : " points"));
  }
}
}  // namespace

std::string FormatPts(const LandmarkSet& set) {
  Require68(set, ".pts");
  std::string out = "version: 1\nn_points: 68\n{\n";
  for (int k = 0; k < kNumIbugPoints; ++k) out += FormatNumber(set.points(0, k)) + " " + FormatNumber(set.points(1, k)) + "\n";
  return out + "}\n";
}

std::string FormatCkplus(const LandmarkSet& set) {
  Require68(set, "CK+ landmark text");
  std::string out;
  for (int k = 0; k < kNumIbugPoints; ++k) out += "   " + FormatNumber(set.points(0, k)) + "   " + FormatNumber(set.points(1, k)) + "\n";
  return out;
}

std::string FormatOpenFaceCsv(const std::vector<LandmarkSet>& sets) {
  std::string out = "frame, face_id, timestamp, confidence, success";
  for (int k = 0; k < kNumIbugPoints; ++k) out += ", x_" + std::to_string(k);
  for (int k = 0; k < kNumIbugPoints; ++k) out += ", y_" + std::to_string(k);
  out += ", detector_score\n";
  for (std::size_t r = 0; r < sets.size(); ++r) {
    Require68(sets[r], "OpenFace CSV");
    // OpenFace's confidence is its landmark tracker's certainty in [0, 1], which dlib does not give:
    // left empty, and dlib's HOG detector score in a column of its own.
    out += "1, " + std::to_string(r) + ", 0, , 1";
    for (int k = 0; k < kNumIbugPoints; ++k) out += ", " + FormatNumber(sets[r].points(0, k));
    for (int k = 0; k < kNumIbugPoints; ++k) out += ", " + FormatNumber(sets[r].points(1, k));
    out += ", " + (sets[r].box && sets[r].box->score ? FormatNumber(*sets[r].box->score) : std::string());
    out += "\n";
  }
  return out;
}

std::string FormatFpFile(const LandmarkSet& set) {
  std::string out = "# MPEG-4 feature points: <group>.<index> x y (pixels, x right, y down)\n";
  const FeaturePoints fps = ToFeaturePoints(set);
  for (int slot = 0; slot < FeaturePoints::kSlots; ++slot) {
    if (!fps.HasSlot(slot)) continue;
    const auto& p = fps.AtSlot(slot);
    out += ToString(FeaturePoints::FpOfSlot(slot)) + " " + FormatNumber(p.x()) + " " + FormatNumber(p.y()) + "\n";
  }
  return out;
}

}  // namespace fapbayes

#include "core/text.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <limits>
#include <fstream>
#include <system_error>

#include <fast_float/fast_float.h>

#include "core/error.hpp"

namespace fapbayes {

void Fail(const Location& at, const std::string& message) { throw InputError(std::string(at.where), at.line, message); }

namespace {
// Whether std::from_chars calls this number out of range (for the rare
// results fast_float rounds to zero or to a subnormal: what libstdc++ does there is its own).
bool StdFromCharsOutOfRange(const char* first, const char* last) {
  double v = 0;
  return std::from_chars(first, last, v).ec == std::errc::result_out_of_range;
}

std::string_view StripPlus(std::string_view token) {
  if (!token.empty() && token.front() == '+' && token.size() > 1 && token[1] != '-' && token[1] != '+') token.remove_prefix(1);
  return token;
}
}  // namespace

namespace {
// The short decimals of data files ("-12.5", "0.25", "1e3"), at most 15
// digits and |10^q| <= 22: w * 10^q or w / 10^-q of two exact doubles, one
// correctly rounded operation (Clinger's fast path), the same as
// std::from_chars. False for anything else, as early as it can tell (then
// fast_float reads the number from its start).
bool ShortDecimal(const char* first, const char* last, double& value, const char*& end) {
  static constexpr double kPow10[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                                      1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
  const char* p = first;
  const bool negative = p < last && *p == '-';
  if (negative) ++p;
  std::uint64_t w = 0;  // at most 15 digits: below 2^53, exact
  int digits = 0, scale = 0;
  for (; p < last && static_cast<unsigned>(*p - '0') < 10; ++p) {
    if (++digits > 15) return false;
    w = w * 10 + static_cast<unsigned>(*p - '0');
  }
  bool any = digits > 0;
  if (p < last && *p == '.') {
    for (++p; p < last && static_cast<unsigned>(*p - '0') < 10; ++p) {
      if (++digits > 15) return false;
      w = w * 10 + static_cast<unsigned>(*p - '0');
      --scale;
      any = true;
    }
  }
  if (!any) return false;
  if (p < last && (*p == 'e' || *p == 'E')) {
    const char* q = p + 1;
    const bool eneg = q < last && *q == '-';
    if (q < last && (*q == '-' || *q == '+')) ++q;
    int e = 0, n = 0;
    for (; q < last && static_cast<unsigned>(*q - '0') < 10; ++q) {
      if (++n > 3) return false;
      e = e * 10 + (*q - '0');
    }
    if (n == 0) return false;  // "1e": the number ends before the e; fast_float says so
    scale += eneg ? -e : e;
    p = q;
  }
  // A letter or another point right after (inf, nan, hex, "1.2.3"): fast_float decides.
  if (p < last && (*p == '.' || ((*p | 0x20) >= 'a' && (*p | 0x20) <= 'z'))) return false;
  if (scale < -22 || scale > 22) return false;
  const double v = scale < 0 ? static_cast<double>(w) / kPow10[-scale] : static_cast<double>(w) * kPow10[scale];
  value = negative ? -v : v;
  end = p;
  return true;
}

// fast_float, with std::from_chars's range errors.
const char* FastFloat(const char* first, const char* last, double& value, std::errc& ec);
}  // namespace

const char* FromCharsDouble(const char* first, const char* last, double& value, std::errc& ec) {
  const char* end = first;
  if (ShortDecimal(first, last, value, end)) {
    ec = std::errc();
    return end;
  }
  return FastFloat(first, last, value, ec);
}

namespace {
const char* FastFloat(const char* first, const char* last, double& value, std::errc& ec) {
  double v = 0;
  const fast_float::from_chars_result r = fast_float::from_chars(first, last, v);
  ec = r.ec;
  if (r.ec != std::errc()) return r.ptr;
  // fast_float rounds what is out of range to infinity or zero where
  // std::from_chars reports it (and leaves the value): the same here (only
  // these rare results are looked at again).
  const auto letters = [&] { return std::any_of(first, r.ptr, [](char c) { return (c | 0x20) == 'i' || (c | 0x20) == 'n'; }); };  // inf, nan: as given
  if (std::isinf(v) && !letters()) {
    ec = std::errc::result_out_of_range;
    return r.ptr;
  }
  if ((v == 0 || std::fpclassify(v) == FP_SUBNORMAL) && !letters()) {
    const char* const mantissa_end = std::find_if(first, r.ptr, [](char c) { return c == 'e' || c == 'E'; });
    if (std::any_of(first, mantissa_end, [](char c) { return c >= '1' && c <= '9'; }) && StdFromCharsOutOfRange(first, last)) {
      ec = std::errc::result_out_of_range;
      return r.ptr;
    }
  }
  value = v;
  return r.ptr;
}
}  // namespace

const char* FromCharsDoubleLong(const char* first, const char* last, double& value, std::errc& ec) { return FastFloat(first, last, value, ec); }

double ParseDouble(std::string_view token, const Location& at, std::string_view what) {
  const std::string_view t = StripPlus(token);
  double value = 0.0;
  const char* end = t.data() + t.size();
  std::errc ec{};
  // A token of 17 characters or more has (nearly always) more digits than the short path takes: straight to fast_float.
  const char* const ptr = t.empty() ? end : t.size() >= 17 ? FastFloat(t.data(), end, value, ec) : FromCharsDouble(t.data(), end, value, ec);
  if (t.empty() || ec == std::errc::invalid_argument || ptr != end) {
    Fail(at, "expected " + std::string(what) + ", found " + Quote(token));
  }
  if (ec == std::errc::result_out_of_range || !std::isfinite(value)) {
    Fail(at, "expected " + std::string(what) + " (a finite number), found " + Quote(token));
  }
  return value;
}

long long ParseInteger(std::string_view token, const Location& at, std::string_view what) {
  const std::string_view t = StripPlus(token);
  long long value = 0;
  const char* end = t.data() + t.size();
  const auto [ptr, ec] = std::from_chars(t.data(), end, value);
  if (t.empty() || ec != std::errc() || ptr != end) {
    Fail(at, "expected " + std::string(what) + ", found " + Quote(token));
  }
  return value;
}

namespace {
inline bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f'; }
}  // namespace

std::string_view Trim(std::string_view s) {
  while (!s.empty() && IsSpace(s.front())) s.remove_prefix(1);
  while (!s.empty() && IsSpace(s.back())) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> SplitWhitespace(std::string_view s) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && IsSpace(s[i])) ++i;
    const std::size_t start = i;
    while (i < s.size() && !IsSpace(s[i])) ++i;
    if (i > start) out.push_back(s.substr(start, i - start));
  }
  return out;
}

std::size_t SplitWhitespace(std::string_view s, std::string_view* tokens, std::size_t max_tokens) {
  std::size_t n = 0, i = 0;
  while (i < s.size()) {
    while (i < s.size() && IsSpace(s[i])) ++i;
    const std::size_t start = i;
    while (i < s.size() && !IsSpace(s[i])) ++i;
    if (i > start) {
      if (n < max_tokens) tokens[n] = s.substr(start, i - start);
      ++n;
    }
  }
  return n;
}

bool StartsWith(std::string_view s, std::string_view prefix) { return s.substr(0, prefix.size()) == prefix; }

std::string ToLower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = AsciiLower(c);
  return out;
}

std::string ReadTextFile(const std::string& path, std::size_t max_bytes) {
  // open + fstat + read + close: the fewest system calls, since CK+ trees
  // are many small files.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    if (errno == ENOENT || errno == ENOTDIR) throw InputError(path, "no such file");
    throw InputError(path, std::string("cannot open: ") + std::strerror(errno));
  }
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) throw InputError(path, std::string("cannot read: ") + std::strerror(errno));
  if (S_ISDIR(st.st_mode)) throw InputError(path, "expected a file, found a directory");
  const auto too_large = [&] {
    return InputError(path, "file is larger than " + std::to_string(max_bytes >> 20) + " MiB; expected a small text file");
  };
  if (S_ISREG(st.st_mode) && static_cast<std::uintmax_t>(st.st_size) > max_bytes) throw too_large();  // refused before reading a byte
  std::string text;
  text.resize(S_ISREG(st.st_mode) ? static_cast<std::size_t>(st.st_size) + 1 : 16384);
  std::size_t used = 0;
  const bool sized = S_ISREG(st.st_mode);
  while (!(sized && used == static_cast<std::size_t>(st.st_size))) {  // a regular file: exactly its size, no extra read for EOF
    if (used == text.size()) {
      if (text.size() > max_bytes) throw too_large();
      text.resize(std::min(text.size() * 2, max_bytes + 1));
    }
    const ssize_t got = ::read(fd, text.data() + used, text.size() - used);
    if (got < 0) {
      if (errno == EINTR) continue;
      throw InputError(path, std::string("read error: ") + std::strerror(errno));
    }
    if (got == 0) break;
    used += static_cast<std::size_t>(got);
    if (used > max_bytes) throw too_large();
  }
  text.resize(used);
  if (Trim(text).empty()) throw InputError(path, "empty file");
  const auto nul = text.find('\0');
  if (nul != std::string::npos) {
    std::size_t line = 1;
    for (std::size_t i = 0; i < nul; ++i) line += text[i] == '\n';
    throw InputError(path, line, "expected text, found binary data (a NUL byte)");
  }
  return text;
}

std::vector<std::string_view> SplitLines(std::string_view text) {
  std::vector<std::string_view> lines;
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(start, end - start);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    lines.push_back(line);
    start = end + 1;
  }
  return lines;
}

LineReader::LineReader(std::istream& in, std::string where) : in_(in), where_(std::move(where)), chunk_(kChunkBytes) {}

bool LineReader::Next(std::string_view& line) {
  std::streambuf* sb = in_.rdbuf();
  if (!sb) return false;
  buffer_.clear();
  bool any = false, too_long = false, in_chunk = false;
  std::string_view found;
  while (true) {
    if (pos_ == end_) {
      if (eof_) break;
      pos_ = 0;
      end_ = static_cast<std::size_t>(std::max<std::streamsize>(0, sb->sgetn(chunk_.data(), static_cast<std::streamsize>(chunk_.size()))));
      if (end_ == 0) {
        eof_ = true;
        break;
      }
    }
    any = true;
    const char* start = chunk_.data() + pos_;
    const std::size_t avail = end_ - pos_;
    const auto* newline = static_cast<const char*>(std::memchr(start, '\n', avail));
    const std::size_t take = newline ? static_cast<std::size_t>(newline - start) : avail;
    pos_ += take + (newline ? 1 : 0);
    if (newline && buffer_.empty() && !too_long) {  // the whole line is in the chunk: no copy
      found = std::string_view(start, take);
      in_chunk = true;
      break;
    }
    const std::size_t room = kMaxLineBytes - std::min(kMaxLineBytes, buffer_.size());
    if (take > room) too_long = true;  // keep reading to the end of the line, storing nothing more
    if (!too_long) buffer_.append(start, take);
    if (newline) break;
  }
  if (!any) return false;
  ++line_number_;
  if (too_long || (in_chunk && found.size() > kMaxLineBytes)) {
    throw InputError(where_, line_number_, "line longer than " + std::to_string(kMaxLineBytes >> 20) + " MiB");
  }
  if (!in_chunk) found = buffer_;
  if (std::memchr(found.data(), 0, found.size())) throw InputError(where_, line_number_, "expected text, found binary data (a NUL byte)");
  if (!found.empty() && found.back() == '\r') found.remove_suffix(1);
  line = found;
  return true;
}

void SplitCsvLine(std::string_view line, const Location& at, std::vector<std::string>& fields) {
  std::size_t i = 0, n = 0;
  while (true) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    if (n == fields.size()) fields.emplace_back();
    std::string& field = fields[n++];  // reused: no allocation once the strings have grown
    field.clear();
    if (i < line.size() && line[i] == '"') {
      ++i;
      bool closed = false;
      while (i < line.size()) {
        if (line[i] == '"') {
          if (i + 1 < line.size() && line[i + 1] == '"') {
            field += '"';
            i += 2;
            continue;
          }
          ++i;
          closed = true;
          break;
        }
        field += line[i++];
      }
      if (!closed) Fail(at, "expected a closing quote in a CSV field, found the end of the line");
      while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
      if (i < line.size() && line[i] != ',') Fail(at, "expected ',' after a quoted CSV field, found " + Quote(line.substr(i, 10)));
    } else {
      const std::size_t start = i;
      while (i < line.size() && line[i] != ',') ++i;
      field.assign(Trim(line.substr(start, i - start)));
    }
    if (i >= line.size()) break;
    ++i;  // the comma
  }
  fields.resize(n);
}

std::vector<std::string> SplitCsvLine(std::string_view line, const Location& at) {
  std::vector<std::string> fields;
  SplitCsvLine(line, at, fields);
  return fields;
}

std::string CsvField(std::string_view field) {
  if (field.find_first_of(",\"\n\r") == std::string_view::npos && Trim(field).size() == field.size()) return std::string(field);
  std::string out = "\"";
  for (char c : field) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

std::string Counted(std::size_t n, const std::string& singular, const std::string& plural) {
  return std::to_string(n) + " " + (n == 1 ? singular : plural.empty() ? singular + "s" : plural);
}

void AppendNumber(std::string& out, double value) {
  if (value == 0.0) value = 0.0;  // no "-0"
  char buf[32];
  const auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, value);
  if (ec == std::errc()) {
    out.append(buf, ptr);
  } else {
    out += "nan";
  }
}

std::string FormatNumber(double value) {
  std::string out;
  AppendNumber(out, value);
  return out;
}

std::string JsonEscape(std::string_view s) {
  std::string out;
  for (char c : s) {
    const auto u = static_cast<unsigned char>(c);
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\r': out += "\\r"; break;
      case '\t': out += "\\t"; break;
      default:
        if (u < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", u);
          out += buf;
        } else {
          out += c;
        }
    }
  }
  return out;
}

}  // namespace fapbayes

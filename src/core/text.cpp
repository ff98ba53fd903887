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
// fast_float's public from_chars, with std::from_chars's range errors.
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

const char* FromCharsDouble(const char* first, const char* last, double& value, std::errc& ec) { return FastFloat(first, last, value, ec); }

double ParseDouble(std::string_view token, const Location& at, std::string_view what) {
  const std::string_view t = StripPlus(token);
  double value = 0.0;
  const char* end = t.data() + t.size();
  std::errc ec{};
  const char* const ptr = t.empty() ? end : FastFloat(t.data(), end, value, ec);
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

std::string Significant(double value, int digits) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*g", digits, value);
  return buffer;
}

std::size_t DisplayWidth(std::string_view text) {
  std::size_t width = 0;
  for (std::size_t i = 0; i < text.size();) {
    const auto b = static_cast<unsigned char>(text[i]);
    const std::size_t n = b < 0x80 ? 1 : (b >> 5) == 0x6 ? 2 : (b >> 4) == 0xE ? 3 : (b >> 3) == 0x1E ? 4 : 0;
    bool valid = n > 0 && i + n <= text.size();
    char32_t cp = n == 1 ? b : n == 2 ? b & 0x1F : n == 3 ? b & 0x0F : b & 0x07;
    for (std::size_t k = 1; valid && k < n; ++k) {
      const auto c = static_cast<unsigned char>(text[i + k]);
      valid = (c & 0xC0) == 0x80;
      cp = (cp << 6) | (c & 0x3F);
    }
    if (!valid) {
      ++width;
      ++i;
      continue;
    }
    i += n;
    const bool combining = (cp >= 0x0300 && cp <= 0x036F) || (cp >= 0x1AB0 && cp <= 0x1AFF) || (cp >= 0x20D0 && cp <= 0x20FF) || (cp >= 0xFE20 && cp <= 0xFE2F) ||
                           cp == 0x200B || cp == 0x200D;
    const bool wide = (cp >= 0x1100 && cp <= 0x115F) || (cp >= 0x2E80 && cp <= 0x303E) || (cp >= 0x3041 && cp <= 0x33FF) || (cp >= 0x3400 && cp <= 0x4DBF) ||
                      (cp >= 0x4E00 && cp <= 0x9FFF) || (cp >= 0xA000 && cp <= 0xA4CF) || (cp >= 0xAC00 && cp <= 0xD7A3) || (cp >= 0xF900 && cp <= 0xFAFF) ||
                      (cp >= 0xFE30 && cp <= 0xFE4F) || (cp >= 0xFF00 && cp <= 0xFF60) || (cp >= 0xFFE0 && cp <= 0xFFE6) || (cp >= 0x1F300 && cp <= 0x1F64F) ||
                      (cp >= 0x1F900 && cp <= 0x1F9FF) || (cp >= 0x20000 && cp <= 0x3FFFD);
    width += combining ? 0 : wide ? 2 : 1;
  }
  return width;
}

bool EndsWith(std::string_view s, std::string_view suffix) { return s.size() >= suffix.size() && s.substr(s.size() - suffix.size()) == suffix; }

std::string ReadTextFile(const std::string& path, std::size_t max_bytes) {
  // open + fstat + read + close: the fewest system calls, since CK+ trees
  // are many small files.
  // O_NONBLOCK: a named pipe without a writer opens at once (and reads as empty) instead of blocking for ever.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd >= 0) ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) & ~O_NONBLOCK);  // then reads wait for data as usual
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
  if (StartsWith(text, kUtf8Bom)) text.erase(0, kUtf8Bom.size());  // a byte-order mark is no content
  // Old Mac line endings (CR alone): read as lines, not as one long line.
  if (text.find('\n') == std::string::npos && text.find('\r') != std::string::npos) std::replace(text.begin(), text.end(), '\r', '\n');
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
  if (line_number_ == 1 && StartsWith(found, kUtf8Bom)) found.remove_prefix(kUtf8Bom.size());  // Excel's "CSV UTF-8"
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

void AppendCsvField(std::string& out, std::string_view field) {
  if (field.find_first_of(",\"\n\r") == std::string_view::npos && Trim(field).size() == field.size()) {
    out += field;
    return;
  }
  out += '"';
  for (char c : field) {
    if (c == '"') out += '"';
    out += c;
  }
  out += '"';
}

std::string CsvField(std::string_view field) {
  std::string out;
  AppendCsvField(out, field);
  return out;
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

void AppendGeneral(std::string& out, double value, int precision) {
  char buf[48];
  out.append(buf, std::to_chars(buf, buf + sizeof buf, value, std::chars_format::general, precision).ptr);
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

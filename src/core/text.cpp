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
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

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
// The powers of ten that 64-bit integers hold.
constexpr std::uint64_t kTen[] = {1,
                                  10,
                                  100,
                                  1000,
                                  10000,
                                  100000,
                                  1000000,
                                  10000000,
                                  100000000,
                                  1000000000,
                                  10000000000,
                                  100000000000,
                                  1000000000000,
                                  10000000000000,
                                  100000000000000,
                                  1000000000000000,
                                  10000000000000000,
                                  100000000000000000,
                                  1000000000000000000};

// The powers of ten that doubles hold exactly.
constexpr double kPow10[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                             1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

// The short decimals of data files ("-12.5", "0.25", "1e3"), at most 15
// digits and |10^q| <= 22: w * 10^q or w / 10^-q of two exact doubles, one
// correctly rounded operation (Clinger's fast path), the same as
// std::from_chars. False for anything else, as early as it can tell (then
// fast_float reads the number from its start).
bool ShortDecimal(const char* first, const char* last, double& value, const char*& end) {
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

namespace {
#if defined(__SSE2__)
// The first `n` (0-8) digit characters at p as a number (p has 8 bytes).
inline std::uint64_t LeadingDigits(const char* p, int n) {
  if (n == 0) return 0;
  std::uint64_t u = 0;
  std::memcpy(&u, p, 8);
  u -= 0x3030303030303030ULL;  // digits to 0-9 (the bytes past n are shifted out below)
  u <<= 8 * (8 - n);           // the n digits become the low-order ones, zeros before them
  return fast_float::parse_eight_digits_unrolled(u + 0x3030303030303030ULL);  // eight digit characters again, the first in the low byte
}

// [-]d{1,8}.d{1,18}, 19 digits at most, not followed by an exponent:
// false for anything else (then fast_float reads it from its start).
inline bool PlainDecimal(const char* first, const char* last, double& value, const char*& end) {
  if (last - first < 33) return false;
  const bool negative = *first == '-';
  const char* const q = first + (negative ? 1 : 0);
  const __m128i zero = _mm_set1_epi8('0'), nine = _mm_set1_epi8(9), dot = _mm_set1_epi8('.');
  const __m128i lo = _mm_loadu_si128(reinterpret_cast<const __m128i*>(q));
  const __m128i hi = _mm_loadu_si128(reinterpret_cast<const __m128i*>(q + 16));
  const __m128i dlo = _mm_sub_epi8(lo, zero), dhi = _mm_sub_epi8(hi, zero);
  const std::uint32_t digit = static_cast<std::uint32_t>(_mm_movemask_epi8(_mm_cmpeq_epi8(_mm_min_epu8(dlo, nine), dlo))) |
                              static_cast<std::uint32_t>(_mm_movemask_epi8(_mm_cmpeq_epi8(_mm_min_epu8(dhi, nine), dhi))) << 16;
  const std::uint32_t point = static_cast<std::uint32_t>(_mm_movemask_epi8(_mm_cmpeq_epi8(lo, dot)));
  const int integer = __builtin_ctzll(~static_cast<std::uint64_t>(digit));  // digits before the point (32 when all are: the high half of ~ is never 0)
  if (integer == 0 || integer > 8 || !((point >> integer) & 1)) return false;
  const int fraction = __builtin_ctzll(~static_cast<std::uint64_t>(digit >> (integer + 1)));
  if (fraction == 0 || integer + fraction > 19) return false;
  const char* const after = q + integer + 1 + fraction;
  if ((*after | 0x20) == 'e' || *after == '.') return false;
  const char* const f = q + integer + 1;
  std::uint64_t w = 0;
  if (fraction <= 8) {
    w = LeadingDigits(f, fraction);
  } else if (fraction <= 16) {
    w = LeadingDigits(f, 8) * kTen[fraction - 8] + LeadingDigits(f + 8, fraction - 8);
  } else {
    w = (LeadingDigits(f, 8) * 100000000 + LeadingDigits(f + 8, 8)) * kTen[fraction - 16] + LeadingDigits(f + 16, fraction - 16);
  }
  w += LeadingDigits(q, integer) * kTen[fraction];  // at most 19 digits: no overflow
  // Eisel-Lemire for every such number (Clinger's division for the short
  // ones would be as exact, but the branch between the two mispredicts).
  const fast_float::adjusted_mantissa am = fast_float::compute_float<fast_float::binary_format<double>>(-fraction, w);
  if (am.power2 < 0) return false;  // the rare case fast_float settles the long way
  fast_float::to_float(negative, am, value);
  end = after;
  return true;
}
#endif
}  // namespace

const char* FromCharsDoubleLong(const char* first, const char* last, double& value, std::errc& ec) {
#if defined(__SSE2__)
  const char* end = first;
  if (PlainDecimal(first, last, value, end)) {
    ec = std::errc();
    return end;
  }
#endif
  return FastFloat(first, last, value, ec);
}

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

namespace {
// AppendGeneral's short path: false when it cannot be sure.
bool ShortGeneral(char* out, char*& end, double value, int precision) {
  if (precision < 1 || precision > 15 || !std::isfinite(value) || value == 0) return false;
  const double a = std::fabs(value);
  if (a < 1e-280 || a > 1e280) return false;  // scaling would leave the normal range
  std::uint64_t bits = 0;
  std::memcpy(&bits, &a, sizeof bits);
  const int exponent2 = static_cast<int>(bits >> 52) - 1023;  // a = 1.m 2^exponent2 (a is normal here)
  int e10 = (exponent2 * 78913) >> 18;  // floor(exponent2 log10(2)): the leading digit's power of ten, or one less
  int k = precision - 1 - e10;           // a * 10^k has `precision` digits before the point, or one more
  double scaled = a;
  for (; k > 22; k -= 22) scaled *= 1e22;  // 1e22 and every power below it are exact: one rounding per step
  for (; k < -22; k += 22) scaled /= 1e22;
  scaled = k >= 0 ? scaled * kPow10[k] : scaled / kPow10[-k];
  if (scaled >= static_cast<double>(kTen[precision])) {  // one rounding more
    scaled /= 10;
    ++e10;
  }
  // At most 15 roundings of 2^-53 each: an error below scaled * 2e-15. Too near a midpoint: not sure.
  const double whole = static_cast<double>(static_cast<std::uint64_t>(scaled));  // floor: scaled is below 10^15
  if (std::fabs(scaled - whole - 0.5) <= scaled * 1e-14) return false;
  std::uint64_t digits = static_cast<std::uint64_t>(whole) + (scaled - whole > 0.5 ? 1 : 0);
  if (digits == kTen[precision]) {
    digits = kTen[precision - 1];
    ++e10;
  }
  static constexpr char kPairs[] =
      "00010203040506070809101112131415161718192021222324252627282930313233343536373839404142434445464748495051525354555657585960616263646566676869"
      "707172737475767778798081828384858687888990919293949596979899";
  char d[32] = {};  // the digits, then room for the fixed-size copies below
  int i = precision;
  for (; i >= 2; i -= 2, digits /= 100) std::memcpy(d + i - 2, kPairs + 2 * (digits % 100), 2);  // two digits per step
  if (i == 1) d[0] = static_cast<char>('0' + digits);
  int n = precision;
  char* p = out;
  if (value < 0) *p++ = '-';
  if (e10 < -4 || e10 >= precision) {  // d.ddde[+-]XX, trailing zeros dropped
    while (n > 1 && d[n - 1] == '0') --n;
    p[0] = d[0];
    p[1] = '.';
    std::memcpy(p + 2, d + 1, 16);
    p += n > 1 ? n + 1 : 1;
    *p++ = 'e';
    *p++ = e10 < 0 ? '-' : '+';
    const int x = std::abs(e10);
    if (x >= 100) *p++ = static_cast<char>('0' + x / 100);
    *p++ = static_cast<char>('0' + x / 10 % 10);
    *p++ = static_cast<char>('0' + x % 10);
  } else if (e10 >= 0) {  // ddd.ddd
    const int integer = e10 + 1;
    while (n > integer && d[n - 1] == '0') --n;
    std::memcpy(p, d, 16);
    p[integer] = '.';
    std::memcpy(p + integer + 1, d + integer, 16);
    p += n > integer ? n + 1 : integer;
  } else {  // 0.000ddd
    while (n > 1 && d[n - 1] == '0') --n;
    std::memcpy(p, "0.000", 5);
    p += 1 - e10;
    std::memcpy(p, d, 16);
    p += n;
  }
  end = p;
  return true;
}
}  // namespace

void AppendGeneral(std::string& out, double value, int precision) {
  char buf[48];
  char* end = buf;
  if (!ShortGeneral(buf, end, value, precision)) end = std::to_chars(buf, buf + sizeof buf, value, std::chars_format::general, precision).ptr;
  out.append(buf, end);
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

// Strict text parsing shared by every reader.
//
// Numbers are parsed to the double std::from_chars gives (by fast_float's
// from_chars, FromCharsDouble below): the whole token must be a finite number
// (NaN and Inf are rejected, so is "12abc"); a leading '+' is allowed.
// Every failure is an InputError naming the file and the line.
#pragma once

#include <cstddef>
#include <istream>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

namespace fapbayes {

// A place in the input, for error messages: file (or other name) and 1-based line (0 = none).
struct Location {
  std::string_view where;
  std::size_t line = 0;
};

[[noreturn]] void Fail(const Location& at, const std::string& message);

// `what` names the quantity in messages, e.g. "x coordinate".
double ParseDouble(std::string_view token, const Location& at, std::string_view what = "a number");

// std::from_chars for a double (general format) from [first, last): the
// same value, the same end, the same error, by fast_float's public
// from_chars (Debian's libfast-float-dev, header-only; GCC 12's
// std::from_chars for doubles is several times slower); what fast_float
// rounds to infinity or zero is reported out of range, as std::from_chars
// does. Returns the end of the number (first when there is none).
const char* FromCharsDouble(const char* first, const char* last, double& value, std::errc& ec);
long long ParseInteger(std::string_view token, const Location& at, std::string_view what = "an integer");

std::string_view Trim(std::string_view s);
std::vector<std::string_view> SplitWhitespace(std::string_view s);
// Without allocating: stores at most max_tokens tokens, returns how many there are.
std::size_t SplitWhitespace(std::string_view s, std::string_view* tokens, std::size_t max_tokens);
bool StartsWith(std::string_view s, std::string_view prefix);
bool EndsWith(std::string_view s, std::string_view suffix);
std::string ToLower(std::string_view s);
// A-Z to a-z, every other byte as it is (what std::tolower does in the "C"
// locale, without its call per character: labels are compared on every row).
constexpr char AsciiLower(char c) { return c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c; }

// Reads a whole file that must be small (landmark files, models, scripts).
// Rejects: missing or unreadable files, directories, empty files, files over
// max_bytes, and binary data (a NUL byte), each with a message naming the path.
std::string ReadTextFile(const std::string& path, std::size_t max_bytes = std::size_t{64} << 20);

// The UTF-8 byte-order mark that some editors (Excel's "CSV UTF-8") put at
// the start of a file: ReadTextFile and LineReader drop it.
inline constexpr std::string_view kUtf8Bom = "\xEF\xBB\xBF";

// The columns `text` takes on a terminal: UTF-8 code points, East Asian
// wide and fullwidth ones (CJK, Hangul, fullwidth forms) 2, combining marks
// 0; a byte that is not valid UTF-8 counts 1.
std::size_t DisplayWidth(std::string_view text);

// Splits text into lines (LF or CRLF); a final line without a newline counts.
std::vector<std::string_view> SplitLines(std::string_view text);

// Reads lines from a stream one at a time without ever holding more than
// kMaxLineBytes of one line (for manifests and CSV files that may be huge).
// A longer line, or a NUL byte, is an InputError naming the line; the next
// call goes on with the line after it. A final "\r" is dropped (CRLF files).
// The stream is read in chunks of kChunkBytes: nothing else may read it
// while the LineReader is in use.
class LineReader {
 public:
  static constexpr std::size_t kMaxLineBytes = std::size_t{1} << 20;
  static constexpr std::size_t kChunkBytes = std::size_t{1} << 16;
  LineReader(std::istream& in, std::string where);
  // False at the end of the input. The view is valid until the next call.
  bool Next(std::string_view& line);
  std::size_t line_number() const { return line_number_; }
  const std::string& where() const { return where_; }

 private:
  std::istream& in_;
  std::string where_;
  std::string buffer_;  // a line that spans chunks
  std::vector<char> chunk_;
  std::size_t pos_ = 0, end_ = 0;
  bool eof_ = false;
  std::size_t line_number_ = 0;
};

// One line of comma-separated values. Fields may be quoted ("a, b" and ""
// for a quote); white space around unquoted fields is trimmed, as in
// OpenFace's "frame, face_id, ..." headers.
std::vector<std::string> SplitCsvLine(std::string_view line, const Location& at);
// The same into `fields`, reusing its strings (for reading many rows).
void SplitCsvLine(std::string_view line, const Location& at, std::vector<std::string>& fields);
// Quotes a field for CSV output when it needs it.
std::string CsvField(std::string_view field);
// The same appended to `out`.
void AppendCsvField(std::string& out, std::string_view field);
// Shortest decimal text that parses back to the same double.
std::string FormatNumber(double value);
// `value` to `digits` significant digits, as printf's %g (for figures a person reads: 0.0009766).
std::string Significant(double value, int digits);
// The same appended to `out` (no string made per number: for writers of many rows).
void AppendNumber(std::string& out, double value);
// `value` to `precision` significant digits (1-17), the text of printf's
// "%.{precision}g" (std::to_chars(general, precision)), appended to `out`.
void AppendGeneral(std::string& out, double value, int precision);
// "1 sample", "2 samples": a count and its noun, singular where it is one
// (`plural` when the noun does not just take an s: "entries").
std::string Counted(std::size_t n, const std::string& singular, const std::string& plural = "");
// Escapes a string for a JSON string literal (without the quotes).
std::string JsonEscape(std::string_view s);

}  // namespace fapbayes

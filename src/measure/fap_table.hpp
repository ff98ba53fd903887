// FAP tables: one row per sample (id, subject, emotion, intensity, gender,
// reference, then one column per FAP named f<number>_<name>), as `extract`
// writes them and `train`, `classify` and `evaluate` read them. Values are
// FAPU counts; an empty cell (CSV) or null (JSON Lines) is a FAP that was
// not available. `reference` (own-neutral or mean-neutral: what the FAPs
// were measured against) may be absent in tables written before there were
// two references: their rows are own-neutral.
#pragma once

#include <fstream>
#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/labels.hpp"
#include "core/text.hpp"

namespace fapbayes {

struct FapRow {
  std::string id;
  std::string subject;
  std::optional<Emotion> emotion;
  Intensity intensity = Intensity::kUnknown;
  Gender gender = Gender::kUnknown;
  Reference reference = Reference::kOwnNeutral;
  Eigen::VectorXd values;  // NaN = unavailable
};

enum class TableFormat { kCsv, kJsonl };
TableFormat ParseTableFormat(const std::string& name);  // "csv", "jsonl"; UsageError otherwise

// The measurement every FAP table is taken to be made with when it does not
// say (the default; a table of another measurement has a measurement column).
inline constexpr const char* kDefaultTableMeasurement = "ckplus-reference";

// Significant digits of the FAP values a table holds by default: 9, what a
// FAP measured from pixel landmarks carries and more (about 5), and what
// reads back the same single-precision float. 0 = the shortest text that
// reads back the same double (up to 17 digits).
inline constexpr int kFapTablePrecision = 9;

class FapTableWriter {
 public:
  // `measurement`: the name of the FAP measurement the rows were made with;
  // any but the default is written in a measurement column (after
  // reference), so that a reader knows it. `precision`: significant digits
  // of the values (1-17, or 0: see kFapTablePrecision); std::invalid_argument otherwise.
  FapTableWriter(std::ostream& out, std::vector<int> faps, TableFormat format, std::string measurement = kDefaultTableMeasurement,
                 int precision = kFapTablePrecision);
  void Write(const FapRow& row);

 private:
  std::ostream& out_;
  std::vector<int> faps_;
  TableFormat format_;
  std::string measurement_;  // "" for the default (no column)
  int precision_;
  std::string Number(double v) const;
};

// Streams a FAP CSV. The header must start with id, subject, emotion,
// intensity, gender (and may have reference next, then measurement); the
// other columns must all be FAP columns. Every row's measurement must be the
// first row's.
class FapTableReader {
 public:
  explicit FapTableReader(const std::string& path);
  const std::vector<int>& faps() const { return faps_; }
  // False at the end; a bad row throws InputError naming the file and line,
  // and the next call goes on after it.
  bool Next(FapRow& row);
  // The next non-blank line and its number, unparsed (false at the end).
  // The view is valid until the next call.
  bool NextLine(std::string_view& line, std::size_t& line_number);
  // Parses one data line (what Next does with it). Const and thread-safe:
  // lines may be parsed on several threads while NextLine is not running.
  void ParseLine(std::string_view line, std::size_t line_number, FapRow& row) const;
  // One pass over a plain line (no quotes), numbers parsed where they lie;
  // false for anything unusual (then ParseLine splits it the general way,
  // which names the problem). The same row as the general way otherwise.
  bool FastParseLine(std::string_view line, FapRow& row) const;
  const std::string& path() const { return path_; }
  std::size_t line_number() const { return lines_->line_number(); }
  // The measurement of the rows as the table says it (its measurement column, first row); "" when it does not say
  // (a table of the default measurement, kDefaultTableMeasurement, or one written before tables said).
  const std::string& measurement() const { return measurement_; }

 private:
  std::string path_;
  std::ifstream file_;
  std::unique_ptr<LineReader> lines_;
  std::vector<int> faps_;
  std::vector<std::string> value_names_;  // "a value of f3_open_jaw", ... for messages
  std::size_t first_fap_ = 5;              // column of the first FAP (6 with a reference column, 7 with a measurement column too)
  bool has_reference_ = false;
  bool has_measurement_ = false;            // column 6
  std::string measurement_;
};

// The largest FAP magnitude read from a table, in FAPU: a FAP is a movement
// in 1/1024ths of the face's own size (angles: 1e-5 rad, so a half turn is
// 314159), and real ones stay within a few thousand; larger values are
// refused as errors naming the value (they would overflow the classifier's
// arithmetic and void the other rows of their batch).
inline constexpr double kMaxFapMagnitude = 1e6;

// True when the file starts like a FAP table (its first line names the
// identity columns and at least one f<number>_<name> column).
bool LooksLikeFapTable(const std::string& path);

}  // namespace fapbayes

#include "measure/fap_table.hpp"

#include <optional>
#include <cstring>
#include <array>
#include <cmath>

#include "core/error.hpp"
#include "landmarks/landmark_io.hpp"
#include "measure/measure.hpp"
#include "mpeg4/faps.hpp"

namespace fapbayes {

namespace {
const std::vector<std::string> kIdentityColumns = {"id", "subject", "emotion", "intensity", "gender"};
}

TableFormat ParseTableFormat(const std::string& name) {
  if (name == "csv") return TableFormat::kCsv;
  if (name == "jsonl") return TableFormat::kJsonl;
  throw UsageError("unknown FAP table format \"" + name + "\": expected csv or jsonl");
}

FapTableWriter::FapTableWriter(std::ostream& out, std::vector<int> faps, TableFormat format, std::string measurement, int precision)
    : out_(out),
      faps_(std::move(faps)),
      format_(format),
      measurement_(measurement == kDefaultTableMeasurement ? std::string() : std::move(measurement)),
      precision_(precision) {
  if (precision_ < 0 || precision_ > 17) throw std::invalid_argument("FapTableWriter: precision must be 0 to 17, found " + std::to_string(precision_));
  if (format_ != TableFormat::kCsv) return;
  for (const auto& c : kIdentityColumns) out_ << c << ',';
  out_ << "reference,";
  if (!measurement_.empty()) out_ << "measurement,";
  for (std::size_t k = 0; k < faps_.size(); ++k) out_ << FapColumnName(faps_[k]) << (k + 1 < faps_.size() ? "," : "\n");
}

std::string FapTableWriter::Number(double v) const {
  std::string s;
  if (precision_ == 0 || v == 0.0) {
    AppendNumber(s, v);  // shortest round trip; 0 for -0
  } else {
    AppendGeneral(s, v, precision_);
  }
  return s;
}

void FapTableWriter::Write(const FapRow& row) {
  const std::string emotion = row.emotion ? std::string(Name(*row.emotion)) : "";
  if (format_ == TableFormat::kCsv) {
    out_ << CsvField(row.id) << ',' << CsvField(row.subject) << ',' << emotion << ',' << Name(row.intensity) << ','
         << Name(row.gender) << ',' << Name(row.reference);
    if (!measurement_.empty()) out_ << ',' << measurement_;
    for (Eigen::Index k = 0; k < row.values.size(); ++k) {
      out_ << ',';
      if (!std::isnan(row.values[k])) out_ << Number(row.values[k]);
    }
    out_ << '\n';
    return;
  }
  out_ << "{\"id\":\"" << JsonEscape(row.id) << "\",\"subject\":\"" << JsonEscape(row.subject) << "\",\"emotion\":";
  if (row.emotion) {
    out_ << '"' << emotion << '"';
  } else {
    out_ << "null";
  }
  out_ << ",\"intensity\":\"" << Name(row.intensity) << "\",\"gender\":\"" << Name(row.gender) << "\",\"reference\":\"" << Name(row.reference) << '"';
  if (!measurement_.empty()) out_ << ",\"measurement\":\"" << JsonEscape(measurement_) << '"';
  for (std::size_t k = 0; k < faps_.size(); ++k) {
    const double v = row.values[static_cast<Eigen::Index>(k)];
    out_ << ",\"" << FapColumnName(faps_[k]) << "\":" << (std::isnan(v) ? std::string("null") : Number(v));
  }
  out_ << "}\n";
}

FapTableReader::FapTableReader(const std::string& path) : path_(path), file_(path, std::ios::binary) {
  if (!file_) throw InputError(path, "cannot open the FAP table");
  lines_ = std::make_unique<LineReader>(file_, path);
  std::string_view header;
  if (!lines_->Next(header) || Trim(header).empty()) throw InputError(path, 1, "expected a FAP table header, found an empty line");
  const auto names = SplitCsvLine(header, {path_, 1});
  for (std::size_t c = 0; c < kIdentityColumns.size(); ++c) {
    if (c >= names.size() || names[c] != kIdentityColumns[c]) {
      Fail({path_, 1}, "expected FAP table columns id,subject,emotion,intensity,gender,f<number>_<name>..., found " +
                           Quote(c < names.size() ? names[c] : std::string("end of line")) + " as column " + std::to_string(c + 1));
    }
  }
  has_reference_ = names.size() > kIdentityColumns.size() && names[kIdentityColumns.size()] == "reference";
  has_measurement_ = has_reference_ && names.size() > kIdentityColumns.size() + 1 && names[kIdentityColumns.size() + 1] == "measurement";
  first_fap_ = kIdentityColumns.size() + has_reference_ + has_measurement_;
  if (has_measurement_) {
    // The table's measurement is its first row's: read before any row is consumed, so that it can be checked before the work.
    std::ifstream peek(path, std::ios::binary);
    LineReader lines(peek, path);
    std::string_view line;
    lines.Next(line);
    while (lines.Next(line) && Trim(line).empty()) {
    }
    if (!Trim(line).empty()) {
      const auto f = SplitCsvLine(line, {path_, lines.line_number()});
      if (f.size() > kIdentityColumns.size() + 1) {
        measurement_ = f[kIdentityColumns.size() + 1];
        try {
          MeasureOptionsByName(measurement_);  // a known one, else an error naming it
        } catch (const UsageError&) {
          Fail({path_, lines.line_number()}, "expected a known FAP measurement (ckplus-reference, no-rigid or raw) in the measurement column, found " + Quote(measurement_));
        }
      }
    }
  }
  for (std::size_t c = first_fap_; c < names.size(); ++c) {
    const auto fap = ParseFapColumnName(names[c]);
    if (!fap) Fail({path_, 1}, "expected a FAP column such as f31_raise_l_i_eyebrow, found " + Quote(names[c]));
    for (int seen : faps_) {
      if (seen == *fap) Fail({path_, 1}, "FAP column " + names[c] + " given twice");
    }
    faps_.push_back(*fap);
    value_names_.push_back("a value of " + FapColumnName(*fap));
  }
  if (faps_.empty()) Fail({path_, 1}, "expected at least one FAP column after gender and reference, found none");
}

bool FapTableReader::NextLine(std::string_view& line, std::size_t& line_number) {
  while (lines_->Next(line)) {
    if (Trim(line).empty()) continue;
    line_number = lines_->line_number();
    return true;
  }
  return false;
}

bool FapTableReader::Next(FapRow& row) {
  std::string_view line;
  std::size_t line_number = 0;
  if (!NextLine(line, line_number)) return false;
  ParseLine(line, line_number, row);
  return true;
}

namespace {
inline bool Blank(char c) { return c == ' ' || c == '\t' || c == '\r'; }
}  // namespace

bool FapTableReader::FastParseLine(std::string_view line, FapRow& row) const {
  const char* p = line.data();
  const char* const end = p + line.size();
  std::array<std::string_view, 8> label;  // the identity columns (at most 6)
  for (std::size_t c = 0; c < first_fap_; ++c) {
    const void* comma = std::memchr(p, ',', static_cast<std::size_t>(end - p));
    if (!comma) return false;
    label[c] = Trim(std::string_view(p, static_cast<std::size_t>(static_cast<const char*>(comma) - p)));
    p = static_cast<const char*>(comma) + 1;
  }
  // A quoted label goes the general way (a quote among the numbers fails their parse below, and goes the same way).
  if (std::memchr(line.data(), '"', static_cast<std::size_t>(p - line.data()))) return false;
  row.values.resize(static_cast<Eigen::Index>(faps_.size()));
  for (std::size_t k = 0; k < faps_.size(); ++k) {  // each number parsed where it lies
    while (p < end && Blank(*p)) ++p;
    double v = std::nan("");
    if (p < end && *p != ',') {
      std::errc ec{};
      const bool plus = *p == '+' && p + 1 < end && p[1] != '+' && p[1] != '-';  // as ParseDouble: one leading + before a digit or point
      const char* const q = FromCharsDouble(plus ? p + 1 : p, end, v, ec);
      if (ec != std::errc() || q == p || !(std::abs(v) <= kMaxFapMagnitude)) return false;  // NaN, inf and huge: the general way
      p = q;
      while (p < end && Blank(*p)) ++p;
    }
    row.values[static_cast<Eigen::Index>(k)] = v;
    if (k + 1 < faps_.size()) {
      if (p == end || *p != ',') return false;
      ++p;
    } else if (p != end) {
      return false;  // more fields, or text after the number
    }
  }
  if (!row.values.array().isFinite().any()) return false;  // no FAP at all: the general way, which says so
  const auto emotion = IsUnknownLabel(label[2]) ? std::optional<Emotion>() : ParseEmotion(label[2]);
  const auto intensity = ParseIntensity(label[3]);
  const auto gender = ParseGender(label[4]);
  const auto reference = has_reference_ ? ParseReference(label[kIdentityColumns.size()]) : std::optional<Reference>(Reference::kOwnNeutral);
  if ((!emotion && !IsUnknownLabel(label[2])) || !intensity || !gender || !reference) return false;
  if (has_measurement_ && label[kIdentityColumns.size() + 1] != measurement_) return false;
  row.id.assign(label[0]);
  row.subject.assign(label[1]);
  row.emotion = emotion;
  row.intensity = *intensity;
  row.gender = *gender;
  row.reference = *reference;
  return true;
}

void FapTableReader::ParseLine(std::string_view line, std::size_t line_number, FapRow& row) const {
  if (FastParseLine(line, row)) return;  // the usual line; anything else the general way, which names the problem
  const Location at{path_, line_number};
  const std::size_t expected = first_fap_ + faps_.size();
  // Fields as views into the line; a line with quotes takes the general CSV splitter.
  std::vector<std::string> quoted;
  std::vector<std::string_view> f;
  f.reserve(expected);
  if (line.find('"') != std::string_view::npos) {
    SplitCsvLine(line, at, quoted);
    for (const auto& q : quoted) f.emplace_back(q);
  } else {
    const char* p = line.data();
    const char* const end = p + line.size();
    const char* start = p;
    for (; p != end; ++p) {  // a plain loop: one memchr call per field cost more than the scan
      if (*p != ',') continue;
      f.push_back(Trim(std::string_view(start, static_cast<std::size_t>(p - start))));
      start = p + 1;
    }
    f.push_back(Trim(std::string_view(start, static_cast<std::size_t>(end - start))));
  }
  if (f.size() != expected) Fail(at, "expected " + std::to_string(expected) + " fields as in the header, found " + std::to_string(f.size()));
  row.id.assign(f[0]);
  row.subject.assign(f[1]);
  row.emotion.reset();
  if (!IsUnknownLabel(f[2])) {
    row.emotion = ParseEmotion(f[2]);
    if (!row.emotion) Fail(at, "expected an emotion (" + EmotionNameList() + ", a synonym such as happy, or empty or unknown), found " + Quote(f[2]));
  }
  const auto intensity = ParseIntensity(f[3]);
  if (!intensity) Fail(at, "expected an intensity (mild, strong, none, unknown), found " + Quote(f[3]));
  row.intensity = *intensity;
  const auto gender = ParseGender(f[4]);
  if (!gender) Fail(at, "expected a gender (female, male, unknown), found " + Quote(f[4]));
  row.gender = *gender;
  row.reference = Reference::kOwnNeutral;
  if (has_reference_) {
    const auto reference = ParseReference(f[kIdentityColumns.size()]);
    if (!reference) Fail(at, "expected a reference (own-neutral, mean-neutral), found " + Quote(f[kIdentityColumns.size()]));
    row.reference = *reference;
  }
  if (has_measurement_ && f[kIdentityColumns.size() + 1] != measurement_) {
    Fail(at, "expected the measurement " + measurement_ + " (as on the first row: a table holds FAPs of one measurement), found " + Quote(f[kIdentityColumns.size() + 1]));
  }
  row.values.resize(static_cast<Eigen::Index>(faps_.size()));
  for (std::size_t k = 0; k < faps_.size(); ++k) {
    const std::string_view cell = f[first_fap_ + k];
    // Empty (or nan, as numpy writes it): unavailable, marginalised by the classifier.
    if (cell.empty() || ToLower(cell) == "nan") {
      row.values[static_cast<Eigen::Index>(k)] = std::nan("");
      continue;
    }
    const double v = ParseDouble(cell, at, value_names_[k]);
    if (!(std::abs(v) <= kMaxFapMagnitude)) {
      Fail(at, "expected " + value_names_[k] + " within +-" + FormatNumber(kMaxFapMagnitude) + " FAPU (a FAP is a movement in fractions of the face's own size), found " +
                   Quote(cell));
    }
    row.values[static_cast<Eigen::Index>(k)] = v;
  }
  if (!row.values.array().isFinite().any()) {
    Fail(at, "expected at least one FAP value, found every one empty (unavailable): a row without any measurement cannot be classified or trained on");
  }
}

bool LooksLikeFapTable(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string first(256, '\0');
  in.read(first.data(), static_cast<std::streamsize>(first.size()));
  first.resize(static_cast<std::size_t>(in.gcount()));
  if (StartsWith(first, kUtf8Bom)) first.erase(0, kUtf8Bom.size());
  if (StartsWith(first, "id,subject,emotion,intensity,gender,f") || StartsWith(first, "id,subject,emotion,intensity,gender,reference,f") ||
      StartsWith(first, "id,subject,emotion,intensity,gender,reference,measurement,f")) {
    return true;
  }
  // Columns in another order, or without id: still a FAP table (FAP columns, no landmark files), so that the
  // reader's message names the column out of place instead of a manifest's missing columns.
  const std::string_view header = std::string_view(first).substr(0, first.find('\n'));
  bool fap_column = false, landmark_column = false;
  for (std::size_t start = 0; start <= header.size();) {
    const std::size_t comma = std::min(header.find(',', start), header.size());
    const std::string name(Trim(header.substr(start, comma - start)));
    fap_column = fap_column || ParseFapColumnName(name).has_value();
    landmark_column = landmark_column || name == "neutral" || name == "expressive";
    start = comma + 1;
  }
  return fap_column && !landmark_column;
}

}  // namespace fapbayes

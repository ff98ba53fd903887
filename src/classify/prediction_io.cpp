#include "classify/prediction_io.hpp"

#include <algorithm>
#include <cstdio>
#include <stdexcept>

#include "core/error.hpp"
#include "core/parallel.hpp"
#include "core/text.hpp"

namespace fapbayes {

PredictionFormat ParsePredictionFormat(const std::string& name) {
  if (name == "table") return PredictionFormat::kTable;
  if (name == "csv") return PredictionFormat::kCsv;
  if (name == "jsonl") return PredictionFormat::kJsonl;
  throw UsageError("unknown prediction format \"" + name + "\": expected table, csv or jsonl");
}

namespace {

}  // namespace

PredictionWriter::PredictionWriter(std::ostream& out, PredictionFormat format, bool with_neutral, int precision)
    : out_(out), format_(format), precision_(precision), columns_(PosteriorColumns(with_neutral)) {
  if (precision < 0 || precision > 17) throw std::invalid_argument("PredictionWriter: precision " + std::to_string(precision) + " outside 0..17");
  Header({{"id", 24}, {"true", 9}});
}

void PredictionWriter::StartFaces() {
  // The header written by the constructor is replaced: nothing else has been written yet.
  Header({{"image", 28}, {"face", 5}, {"left", 7}, {"top", 7}, {"width", 7}, {"height", 7}, {"score", 7}});
}

void PredictionWriter::Header(const std::vector<std::pair<std::string, std::size_t>>& keys) {
  header_.clear();
  table_.clear();
  if (format_ == PredictionFormat::kJsonl) return;
  std::vector<std::string> names;
  for (const auto& key : keys) names.push_back(key.first);
  for (const char* name : {"predicted", "intensity", "reference"}) names.emplace_back(name);
  if (format_ == PredictionFormat::kTable) {
    for (Emotion e : columns_) names.emplace_back(Name(e));
    table_.push_back(std::move(names));
    return;
  }
  for (const auto& name : names) header_ += name + ",";
  header_.pop_back();
  for (Emotion e : columns_) header_ += ",p_" + std::string(Name(e));
  header_ += '\n';
}

void PredictionWriter::AppendNumber(std::string& line, double v) const {
  if (precision_ == 0) {
    fapbayes::AppendNumber(line, v);
    return;
  }
  AppendGeneral(line, v, precision_);
}

void PredictionWriter::StartLine() {
  if (!header_.empty()) {
    out_.write(header_.data(), static_cast<std::streamsize>(header_.size()));
    header_.clear();
  }
  line_.clear();
}

void PredictionWriter::AppendRest(std::string& line, Reference reference, const Prediction& p) const {
  if (format_ == PredictionFormat::kCsv) {
    line += Name(p.emotion);
    line += ',';
    line += Name(p.intensity);
    line += ',';
    line += Name(reference);
    for (Emotion e : columns_) {
      line += ',';
      AppendNumber(line, p.posterior[static_cast<std::size_t>(e)]);
    }
  } else {
    line += "\"predicted\":\"";
    line += Name(p.emotion);
    line += "\",\"intensity\":\"";
    line += Name(p.intensity);
    line += "\",\"reference\":\"";
    line += Name(reference);
    line += "\",\"posterior\":{";
    for (std::size_t k = 0; k < columns_.size(); ++k) {
      line += k ? ",\"" : "\"";
      line += Name(columns_[k]);
      line += "\":";
      AppendNumber(line, p.posterior[static_cast<std::size_t>(columns_[k])]);
    }
    line += "}}";
  }
  line += '\n';
}

void PredictionWriter::AppendRow(std::string& line, std::string_view id, std::optional<Emotion> truth, Reference reference, const Prediction& p) const {
  if (format_ == PredictionFormat::kCsv) {  // straight into the line, no strings made
    AppendCsvField(line, id);
    line += ',';
    if (truth) line += Name(*truth);
    line += ',';
  } else {
    line += "{\"id\":\"";
    line += JsonEscape(id);
    line += "\",\"true\":";
    if (truth) {
      line += '"';
      line += Name(*truth);
      line += '"';
    } else {
      line += "null";
    }
    line += ',';
  }
  AppendRest(line, reference, p);
}

void PredictionWriter::Finish(const std::vector<std::pair<std::string, std::size_t>>& keys, bool wrong, Reference reference, const Prediction& p) {
  if (format_ == PredictionFormat::kTable) {  // held until Close, which aligns the columns to their widest cell
    std::vector<std::string> cells;
    for (const auto& key : keys) cells.push_back(key.first);
    cells.push_back(std::string(Name(p.emotion)) + (wrong ? "*" : ""));
    cells.emplace_back(Name(p.intensity));
    cells.emplace_back(Name(reference));
    for (Emotion e : columns_) {
      char buf[16];
      std::snprintf(buf, sizeof buf, "%.3f", p.posterior[static_cast<std::size_t>(e)]);
      cells.emplace_back(buf);
    }
    table_.push_back(std::move(cells));
    any_wrong_ = any_wrong_ || wrong;
    return;
  }
  StartLine();
  if (format_ == PredictionFormat::kJsonl) line_ += '{';
  for (const auto& [value, width] : keys) {  // CSV fields, or "name":value already JSON
    line_ += value;
    line_ += ',';
  }
  AppendRest(line_, reference, p);
  out_.write(line_.data(), static_cast<std::streamsize>(line_.size()));
}

void PredictionWriter::Write(std::string_view id, std::optional<Emotion> truth, Reference reference, const Prediction& p) {
  if (format_ == PredictionFormat::kTable) {
    const std::string t = truth ? std::string(Name(*truth)) : std::string("-");
    Finish({{std::string(id), 0}, {t, 0}}, truth && *truth != p.emotion, reference, p);
    return;
  }
  StartLine();
  AppendRow(line_, id, truth, reference, p);
  out_.write(line_.data(), static_cast<std::streamsize>(line_.size()));
}

void PredictionWriter::WriteRows(const std::vector<Row>& rows, int threads) {
  if (format_ == PredictionFormat::kTable || rows.size() < 256) {
    for (const Row& r : rows) Write(r.id, r.truth, r.reference, *r.prediction);
    return;
  }
  StartLine();
  const std::size_t parts = std::min<std::size_t>(ThreadCount(threads), 8);
  std::vector<std::string>& text = parts_;  // kept from call to call: their memory is reused
  text.resize(parts);
  ParallelFor(parts, threads, [&](std::size_t part) {
    text[part].clear();
    for (std::size_t k = part * rows.size() / parts; k < (part + 1) * rows.size() / parts; ++k) {
      AppendRow(text[part], rows[k].id, rows[k].truth, rows[k].reference, *rows[k].prediction);
    }
  });
  for (std::size_t part = 0; part < parts; ++part) out_.write(text[part].data(), static_cast<std::streamsize>(text[part].size()));
}

void PredictionWriter::WriteFace(const Face& face, Reference reference, const Prediction& p) {
  const std::vector<std::pair<std::string, double>> numbers = {{"left", face.left}, {"top", face.top}, {"width", face.width}, {"height", face.height}, {"score", face.score}};
  std::vector<std::pair<std::string, std::size_t>> keys;
  if (format_ == PredictionFormat::kJsonl) {
    keys.push_back({"\"image\":\"" + JsonEscape(face.image) + "\"", 0});
    keys.push_back({"\"face\":" + std::to_string(face.index), 0});
    for (const auto& [name, v] : numbers) {
      line_.clear();
      AppendNumber(line_, v);
      keys.push_back({"\"" + name + "\":" + line_, 0});
    }
  } else {
    keys.push_back({format_ == PredictionFormat::kCsv ? CsvField(face.image) : face.image, 0});
    keys.push_back({std::to_string(face.index), 0});
    for (const auto& [name, v] : numbers) {
      line_.clear();
      if (name == "score" && format_ == PredictionFormat::kTable) {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%.3f", v);
        line_ = buf;
      } else {
        AppendNumber(line_, v);  // the box is whole pixels; the score to --precision digits
      }
      keys.push_back({line_, 0});
    }
  }
  Finish(keys, false, reference, p);
}

void PredictionWriter::Close() {
  out_.write(header_.data(), static_cast<std::streamsize>(header_.size()));
  header_.clear();
  if (table_.empty()) return;
  std::vector<std::size_t> width(table_.front().size(), 0);
  for (const auto& row : table_) {
    for (std::size_t c = 0; c < row.size() && c < width.size(); ++c) width[c] = std::max(width[c], DisplayWidth(row[c]));
  }
  std::string text;
  for (const auto& row : table_) {
    std::string line;
    for (std::size_t c = 0; c < row.size(); ++c) {
      line += row[c];
      if (c + 1 < row.size()) line += std::string(width[c] - DisplayWidth(row[c]) + 2, ' ');
    }
    text += line + "\n";
  }
  if (any_wrong_) text += "(* = the predicted emotion is not the true one)\n";
  table_.clear();
  out_.write(text.data(), static_cast<std::streamsize>(text.size()));
}

}  // namespace fapbayes

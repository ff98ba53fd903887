#include "classify/prediction_io.hpp"

#include <charconv>
#include <cstdio>
#include <stdexcept>

#include "core/error.hpp"
#include "core/text.hpp"

namespace fapbayes {

PredictionFormat ParsePredictionFormat(const std::string& name) {
  if (name == "table") return PredictionFormat::kTable;
  if (name == "csv") return PredictionFormat::kCsv;
  if (name == "jsonl") return PredictionFormat::kJsonl;
  throw UsageError("unknown prediction format \"" + name + "\": expected table, csv or jsonl");
}

namespace {
std::string Pad(const std::string& s, std::size_t width) { return s.size() >= width ? s + " " : s + std::string(width - s.size(), ' '); }
}  // namespace

PredictionWriter::PredictionWriter(std::ostream& out, PredictionFormat format, bool with_neutral, int precision)
    : out_(out), format_(format), precision_(precision), columns_(PosteriorColumns(with_neutral)) {
  if (precision < 0 || precision > 17) throw std::invalid_argument("PredictionWriter: precision " + std::to_string(precision) + " outside 0..17");
  Header({{"id", 24}, {"true", 9}});
}

void PredictionWriter::StartFaces() {
  faces_ = true;
  // The header written by the constructor is replaced: nothing else has been written yet.
  Header({{"image", 28}, {"face", 5}, {"left", 7}, {"top", 7}, {"width", 7}, {"height", 7}, {"score", 7}});
}

void PredictionWriter::Header(const std::vector<std::pair<std::string, std::size_t>>& keys) {
  header_.clear();
  if (format_ == PredictionFormat::kJsonl) return;
  const bool csv = format_ == PredictionFormat::kCsv;
  for (const auto& [name, width] : keys) header_ += csv ? name + "," : Pad(name, width);
  for (const auto& [name, width] : std::vector<std::pair<std::string, std::size_t>>{{"predicted", 10}, {"intensity", 10}, {"reference", 13}}) {
    header_ += csv ? name : Pad(name, width);
    if (csv) header_ += ",";
  }
  if (csv) header_.pop_back();
  for (Emotion e : columns_) header_ += csv ? ",p_" + std::string(Name(e)) : Pad(std::string(Name(e)), 9);
  header_ += '\n';
}

void PredictionWriter::AppendNumber(double v) {
  if (precision_ == 0) {
    line_ += FormatNumber(v);
    return;
  }
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, precision_);
  line_.append(buf, r.ptr);
}

void PredictionWriter::Finish(const std::vector<std::pair<std::string, std::size_t>>& keys, bool wrong, Reference reference, const Prediction& p) {
  if (!header_.empty()) {
    out_.write(header_.data(), static_cast<std::streamsize>(header_.size()));
    header_.clear();
  }
  line_.clear();
  switch (format_) {
    case PredictionFormat::kCsv:
      for (const auto& [value, width] : keys) {
        line_ += value;
        line_ += ',';
      }
      line_ += Name(p.emotion);
      line_ += ',';
      line_ += Name(p.intensity);
      line_ += ',';
      line_ += Name(reference);
      for (Emotion e : columns_) {
        line_ += ',';
        AppendNumber(p.posterior[static_cast<std::size_t>(e)]);
      }
      break;
    case PredictionFormat::kJsonl:
      line_ += '{';
      for (const auto& [value, width] : keys) {
        line_ += value;  // "name":value, already JSON
        line_ += ',';
      }
      line_ += "\"predicted\":\"" + std::string(Name(p.emotion)) + "\",\"intensity\":\"" + std::string(Name(p.intensity)) + "\",\"reference\":\"" +
               std::string(Name(reference)) + "\",\"posterior\":{";
      for (std::size_t k = 0; k < columns_.size(); ++k) {
        line_ += (k ? ",\"" : "\"") + std::string(Name(columns_[k])) + "\":";
        AppendNumber(p.posterior[static_cast<std::size_t>(columns_[k])]);
      }
      line_ += "}}";
      break;
    case PredictionFormat::kTable: {
      for (const auto& [value, width] : keys) line_ += Pad(value, width);
      line_ += Pad(std::string(Name(p.emotion)) + (wrong ? "*" : ""), 10) + Pad(std::string(Name(p.intensity)), 10) + Pad(std::string(Name(reference)), 13);
      for (Emotion e : columns_) {
        char buf[16];
        std::snprintf(buf, sizeof buf, "%.3f", p.posterior[static_cast<std::size_t>(e)]);
        line_ += Pad(buf, 9);
      }
      break;
    }
  }
  line_ += '\n';
  out_.write(line_.data(), static_cast<std::streamsize>(line_.size()));
}

void PredictionWriter::Write(const std::string& id, std::optional<Emotion> truth, Reference reference, const Prediction& p) {
  const std::string t = truth ? std::string(Name(*truth)) : std::string();
  const bool wrong = truth && *truth != p.emotion;
  switch (format_) {
    case PredictionFormat::kCsv: Finish({{CsvField(id), 0}, {t, 0}}, wrong, reference, p); break;
    case PredictionFormat::kJsonl:
      Finish({{"\"id\":\"" + JsonEscape(id) + "\"", 0}, {"\"true\":" + (truth ? "\"" + t + "\"" : std::string("null")), 0}}, wrong, reference, p);
      break;
    case PredictionFormat::kTable: Finish({{id, 24}, {t.empty() ? "-" : t, 9}}, wrong, reference, p); break;
  }
}

void PredictionWriter::WriteFace(const Face& face, Reference reference, const Prediction& p) {
  const std::vector<std::pair<std::string, double>> numbers = {{"left", face.left}, {"top", face.top}, {"width", face.width}, {"height", face.height}, {"score", face.score}};
  std::vector<std::pair<std::string, std::size_t>> keys;
  if (format_ == PredictionFormat::kJsonl) {
    keys.push_back({"\"image\":\"" + JsonEscape(face.image) + "\"", 0});
    keys.push_back({"\"face\":" + std::to_string(face.index), 0});
    for (const auto& [name, v] : numbers) keys.push_back({"\"" + name + "\":" + FormatNumber(v), 0});
  } else {
    keys.push_back({format_ == PredictionFormat::kCsv ? CsvField(face.image) : face.image, 28});
    keys.push_back({std::to_string(face.index), 5});
    for (const auto& [name, v] : numbers) keys.push_back({FormatNumber(v), 7});
  }
  Finish(keys, false, reference, p);
}

}  // namespace fapbayes

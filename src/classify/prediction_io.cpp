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

PredictionWriter::PredictionWriter(std::ostream& out, PredictionFormat format, int precision) : out_(out), format_(format), precision_(precision) {
  if (precision < 0 || precision > 17) throw std::invalid_argument("PredictionWriter: precision " + std::to_string(precision) + " outside 0..17");
  if (format_ == PredictionFormat::kCsv) {
    out_ << "id,true,predicted,intensity";
    for (const auto& info : Emotions()) out_ << ",p_" << info.name;
    out_ << '\n';
  } else if (format_ == PredictionFormat::kTable) {
    out_ << Pad("id", 24) << Pad("true", 9) << Pad("predicted", 10) << Pad("intensity", 10);
    for (const auto& info : Emotions()) out_ << Pad(std::string(info.name), 9);
    out_ << '\n';
  }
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

void PredictionWriter::Write(const std::string& id, std::optional<Emotion> truth, const Prediction& p) {
  const std::string_view t = truth ? Name(*truth) : std::string_view();
  switch (format_) {
    case PredictionFormat::kCsv:
      line_.clear();
      line_ += CsvField(id);
      line_ += ',';
      line_ += t;
      line_ += ',';
      line_ += Name(p.emotion);
      line_ += ',';
      line_ += Name(p.intensity);
      for (double v : p.posterior) {
        line_ += ',';
        AppendNumber(v);
      }
      line_ += '\n';
      out_.write(line_.data(), static_cast<std::streamsize>(line_.size()));
      break;
    case PredictionFormat::kJsonl: {
      out_ << "{\"id\":\"" << JsonEscape(id) << "\",\"true\":" << (truth ? "\"" + std::string(t) + "\"" : std::string("null")) << ",\"predicted\":\""
           << Name(p.emotion) << "\",\"intensity\":\"" << Name(p.intensity) << "\",\"posterior\":{";
      for (std::size_t e = 0; e < p.posterior.size(); ++e) {
        line_.clear();
        AppendNumber(p.posterior[e]);
        out_ << (e ? "," : "") << '"' << Emotions()[e].name << "\":" << line_;
      }
      out_ << "}}\n";
      break;
    }
    case PredictionFormat::kTable: {
      out_ << Pad(id, 24) << Pad(t.empty() ? "-" : std::string(t), 9) << Pad(std::string(Name(p.emotion)) + (truth && *truth != p.emotion ? "*" : ""), 10)
           << Pad(std::string(Name(p.intensity)), 10);
      for (double v : p.posterior) {
        char buf[16];
        std::snprintf(buf, sizeof buf, "%.3f", v);
        out_ << Pad(buf, 9);
      }
      out_ << '\n';
      break;
    }
  }
}

}  // namespace fapbayes

#include "classify/prediction_io.hpp"

#include <cstdio>

#include "core/error.hpp"
#include "core/text.hpp"

namespace fapbayes {

PredictionFormat ParsePredictionFormat(const std::string& name) {
  if (name == "table") return PredictionFormat::kTable;
  if (name == "csv") return PredictionFormat::kCsv;
  if (name == "jsonl") return PredictionFormat::kJsonl;
  throw UsageError("unknown --format \"" + name + "\": expected table, csv or jsonl");
}

namespace {
std::string Pad(const std::string& s, std::size_t width) { return s.size() >= width ? s + " " : s + std::string(width - s.size(), ' '); }
}  // namespace

PredictionWriter::PredictionWriter(std::ostream& out, PredictionFormat format) : out_(out), format_(format) {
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

void PredictionWriter::Write(const std::string& id, std::optional<Emotion> truth, const Prediction& p) {
  const std::string t = truth ? std::string(Name(*truth)) : "";
  switch (format_) {
    case PredictionFormat::kCsv:
      out_ << CsvField(id) << ',' << t << ',' << Name(p.emotion) << ',' << Name(p.intensity);
      for (double v : p.posterior) out_ << ',' << FormatNumber(v);
      out_ << '\n';
      break;
    case PredictionFormat::kJsonl: {
      out_ << "{\"id\":\"" << JsonEscape(id) << "\",\"true\":" << (truth ? "\"" + t + "\"" : std::string("null")) << ",\"predicted\":\""
           << Name(p.emotion) << "\",\"intensity\":\"" << Name(p.intensity) << "\",\"posterior\":{";
      for (std::size_t e = 0; e < p.posterior.size(); ++e) {
        out_ << (e ? "," : "") << '"' << Emotions()[e].name << "\":" << FormatNumber(p.posterior[e]);
      }
      out_ << "}}\n";
      break;
    }
    case PredictionFormat::kTable: {
      out_ << Pad(id, 24) << Pad(t.empty() ? "-" : t, 9) << Pad(std::string(Name(p.emotion)) + (truth && *truth != p.emotion ? "*" : ""), 10)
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

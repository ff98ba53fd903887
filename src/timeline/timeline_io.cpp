#include "timeline/timeline_io.hpp"

#include <cmath>

#include "core/text.hpp"
#include "mpeg4/faps.hpp"

namespace fapbayes {

namespace {
// One escaping for every writer (core/text): CSV fields quoted where they need it, JSON strings escaped.
std::string JsonString(const std::string& s) { return "\"" + JsonEscape(s) + "\""; }
}  // namespace

void WriteTimelineHeader(std::ostream& out, TimelineFormat format, const std::vector<int>* faps) {
  if (format != TimelineFormat::kCsv) return;
  out << "source,face_id,frame,time,status,fit,neutral_used,neutral_n,emotion,intensity";
  for (Emotion e : PosteriorColumns(true)) out << ",p_" << Name(e);
  for (Emotion e : PosteriorColumns(true)) out << ",raw_" << Name(e);
  if (faps) {
    for (int f : *faps) out << ',' << FapColumnName(f);
  }
  out << '\n';
}

void WriteTimeline(std::ostream& out, const Timeline& t, TimelineFormat format, const std::vector<int>* faps) {
  const std::vector<Emotion> columns = PosteriorColumns(true);
  const std::string prefix = CsvField(t.source) + ',' + std::to_string(t.face_id) + ',';
  std::string line;  // each CSV row built here and written whole (a stream's per-field calls cost more than the numbers)
  for (const TimelineFrame& f : t.frames) {
    if (format == TimelineFormat::kCsv) {
      line = prefix;
      line += std::to_string(f.frame);
      line += ',';
      AppendNumber(line, f.time);
      ((line += ',') += Name(f.status)) += ',';
      if (std::isfinite(f.fit)) AppendNumber(line, f.fit);
      line += f.neutral_used ? ",1," : ",0,";
      line += std::to_string(f.neutral_n);
      ((line += ',') += Name(f.emotion)) += ',';
      line += Name(f.intensity);
      for (Emotion e : columns) {
        line += ',';
        AppendNumber(line, f.filtered[static_cast<std::size_t>(e)]);
      }
      for (Emotion e : columns) {
        line += ',';
        if (f.classified) AppendNumber(line, f.raw[static_cast<std::size_t>(e)]);
      }
      if (faps) {
        for (std::size_t j = 0; j < faps->size(); ++j) {
          line += ',';
          if (f.classified && std::isfinite(f.faps[static_cast<Eigen::Index>(j)])) AppendNumber(line, f.faps[static_cast<Eigen::Index>(j)]);
        }
      }
      line += '\n';
      out.write(line.data(), static_cast<std::streamsize>(line.size()));
      continue;
    }
    out << "{\"source\":" << JsonString(t.source) << ",\"face_id\":" << t.face_id << ",\"frame\":" << f.frame << ",\"time\":" << FormatNumber(f.time)
        << ",\"status\":\"" << Name(f.status) << "\",\"fit\":" << (std::isfinite(f.fit) ? FormatNumber(f.fit) : "null")
        << ",\"neutral_used\":" << (f.neutral_used ? "true" : "false") << ",\"neutral_n\":" << f.neutral_n << ",\"emotion\":\""
        << Name(f.emotion) << "\",\"intensity\":\"" << Name(f.intensity) << "\",\"posteriors\":{";
    for (std::size_t j = 0; j < columns.size(); ++j) out << (j ? "," : "") << '"' << Name(columns[j]) << "\":" << FormatNumber(f.filtered[static_cast<std::size_t>(columns[j])]);
    out << "},\"raw\":";
    if (!f.classified) {
      out << "null";
    } else {
      out << '{';
      for (std::size_t j = 0; j < columns.size(); ++j) out << (j ? "," : "") << '"' << Name(columns[j]) << "\":" << FormatNumber(f.raw[static_cast<std::size_t>(columns[j])]);
      out << '}';
    }
    if (!f.error.empty()) out << ",\"error\":" << JsonString(f.error);
    if (faps && f.classified) {
      out << ",\"faps\":{";
      for (std::size_t j = 0; j < faps->size(); ++j) {
        const double v = f.faps[static_cast<Eigen::Index>(j)];
        out << (j ? "," : "") << '"' << FapColumnName((*faps)[j]) << "\":" << (std::isfinite(v) ? FormatNumber(v) : "null");
      }
      out << '}';
    }
    out << "}\n";
  }
}

void WriteEventsHeader(std::ostream& out, TimelineFormat format) {
  if (format == TimelineFormat::kCsv) out << "source,face_id,emotion,onset,apex,offset,onset_frame,apex_frame,offset_frame,peak\n";
}

void WriteEvents(std::ostream& out, const Timeline& t, TimelineFormat format) {
  for (const TimelineEvent& e : t.events) {
    const TimelineFrame &a = t.frames[e.onset], &b = t.frames[e.apex], &c = t.frames[e.offset];
    if (format == TimelineFormat::kJsonl) {
      out << "{\"source\":" << JsonString(t.source) << ",\"face_id\":" << t.face_id << ",\"emotion\":\"" << Name(e.emotion) << "\",\"onset\":" << FormatNumber(a.time)
          << ",\"apex\":" << FormatNumber(b.time) << ",\"offset\":" << FormatNumber(c.time) << ",\"onset_frame\":" << a.frame << ",\"apex_frame\":" << b.frame
          << ",\"offset_frame\":" << c.frame << ",\"peak\":" << FormatNumber(e.peak) << "}\n";
      continue;
    }
    out << CsvField(t.source) << ',' << t.face_id << ',' << Name(e.emotion) << ',' << FormatNumber(a.time) << ',' << FormatNumber(b.time) << ','
        << FormatNumber(c.time) << ',' << a.frame << ',' << b.frame << ',' << c.frame << ',' << FormatNumber(e.peak) << '\n';
  }
}

}  // namespace fapbayes

// Timelines and their events written as CSV or JSON lines (one escaping
// for every writer: core/text). Times in seconds, FAPs in FAPU, posteriors
// in [0, 1]; numbers as core/text formats them (shortest round trip).
#pragma once

#include <ostream>
#include <vector>

#include "timeline/timeline.hpp"

namespace fapbayes {

// Writers: CSV (a header, then one row per frame) or JSON lines.
// Columns: source, face_id, frame, time, status, fit, neutral_used (0/1),
// neutral_n, emotion, intensity,
// p_<class> (filtered, the six and neutral), raw_<class>, and with faps the
// FAP columns (f3_open_jaw, ...; empty where not classified).
enum class TimelineFormat { kCsv, kJsonl };
void WriteTimelineHeader(std::ostream& out, TimelineFormat format, const std::vector<int>* faps);
void WriteTimeline(std::ostream& out, const Timeline& t, TimelineFormat format, const std::vector<int>* faps);
// Events as CSV: source, face_id, emotion, onset, apex, offset (seconds), onset_frame, apex_frame, offset_frame, peak.
// The events as CSV (with its header) or as JSON lines (no header), as the timelines are.
void WriteEventsHeader(std::ostream& out, TimelineFormat format = TimelineFormat::kCsv);
void WriteEvents(std::ostream& out, const Timeline& t, TimelineFormat format = TimelineFormat::kCsv);

}  // namespace fapbayes

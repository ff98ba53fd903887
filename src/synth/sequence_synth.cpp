#include "synth/sequence_synth.hpp"

#include <cmath>
#include <sstream>

#include "core/error.hpp"
#include "core/random.hpp"
#include "core/text.hpp"
#include "mpeg4/ibug68.hpp"
#include "synth/face_synth.hpp"

namespace fapbayes {

void ForEachSyntheticFrame(const Animation& a, const NeutralFace& face, const SequenceSynthOptions& options,
                          const std::function<void(const SyntheticFrame&)>& visit, LandmarkSet* neutral) {
  if (!(options.noise >= 0) || !(options.face_size > 0)) throw UsageError("the noise must be >= 0 pixels and the face size > 0");
  Random rng(options.seed);
  FaceOptions fo;
  fo.face_size = options.face_size;
  LandmarkSet rest = SynthesizeNeutral(face, fo, rng);
  rest.source = "synthetic neutral";
  const Eigen::Vector2d centre = rest.points.rowwise().mean();
  const auto T = static_cast<std::size_t>(a.values.rows());
  SyntheticFrame out;
  for (std::size_t f = 0; f < T; ++f) {
    const double t = static_cast<double>(f) / a.fps;
    LandmarkSet frame = ApplyFaps(rest, a.faps, a.values.row(static_cast<Eigen::Index>(f)).transpose());
    if (options.head_motion) {
      const double pi = 3.14159265358979323846;
      const double angle = 6.0 * pi / 180.0 * std::sin(2 * pi * t / 7.0);
      const double scale = 1.0 + 0.05 * std::sin(2 * pi * t / 5.0);
      const Eigen::Vector2d shift(12.0 * std::sin(2 * pi * t / 3.0), 6.0 * std::sin(2 * pi * t / 4.0));
      Eigen::Matrix2d r;
      r << std::cos(angle), -std::sin(angle), std::sin(angle), std::cos(angle);
      frame.points = ((scale * r) * (frame.points.colwise() - centre)).colwise() + (centre + shift);
    }
    if (options.noise > 0) frame = AddNoise(frame, options.noise, rng);
    frame.source = "synthetic frame " + std::to_string(f + 1);
    const std::size_t seg = a.segment[f];
    const bool second = a.progress[f] >= 0.5 && seg + 1 < a.key_emotions.size();
    out.index = f;
    out.landmarks = std::move(frame);
    out.time = t;
    out.truth = a.key_emotions[second ? seg + 1 : seg];
    out.truth_intensity = a.key_intensities[second ? seg + 1 : seg];
    out.in_transition = a.progress[f] >= 0.25 && a.progress[f] <= 0.75 && a.key_emotions[seg] != a.key_emotions[std::min(seg + 1, a.key_emotions.size() - 1)];
    visit(out);
  }
  if (neutral) *neutral = std::move(rest);
}

SyntheticSequence SynthesizeSequence(const Animation& a, const NeutralFace& face, const SequenceSynthOptions& options) {
  SyntheticSequence s;
  ForEachSyntheticFrame(
      a, face, options,
      [&](const SyntheticFrame& f) {
        s.frames.push_back(f.landmarks);
        s.times.push_back(f.time);
        s.truth.push_back(f.truth);
        s.truth_intensity.push_back(f.truth_intensity);
        s.in_transition.push_back(f.in_transition);
      },
      &s.neutral);
  return s;
}

namespace {
void WriteCsvHeader(std::ostream& out) {
  out << "frame, face_id, timestamp, confidence, success";
  for (int k = 0; k < kNumIbugPoints; ++k) out << ", x_" << k;
  for (int k = 0; k < kNumIbugPoints; ++k) out << ", y_" << k;
  out << ", true_emotion, true_intensity, in_transition\n";
}
void WriteCsvRow(std::ostream& out, const SyntheticFrame& f) {
  std::string line = std::to_string(f.index + 1) + ", 0, " + FormatNumber(f.time) + ", 1, 1";
  for (int k = 0; k < kNumIbugPoints; ++k) line += ", " + FormatNumber(f.landmarks.points(0, k));
  for (int k = 0; k < kNumIbugPoints; ++k) line += ", " + FormatNumber(f.landmarks.points(1, k));
  line += ", " + std::string(Name(f.truth)) + ", " + std::string(Name(f.truth_intensity)) + ", " + (f.in_transition ? "1" : "0") + "\n";
  out << line;
}
}  // namespace

std::string FormatSequenceCsv(const SyntheticSequence& s) {
  std::ostringstream out;
  WriteCsvHeader(out);
  for (std::size_t f = 0; f < s.frames.size(); ++f) {
    WriteCsvRow(out, {f, s.frames[f], s.times[f], s.truth[f], s.truth_intensity[f], s.in_transition[f]});
  }
  return out.str();
}

void WriteSequenceCsv(std::ostream& out, const Animation& a, const NeutralFace& face, const SequenceSynthOptions& options) {
  WriteCsvHeader(out);
  ForEachSyntheticFrame(a, face, options, [&](const SyntheticFrame& f) { WriteCsvRow(out, f); });
}

}  // namespace fapbayes

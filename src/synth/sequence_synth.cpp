#include "synth/sequence_synth.hpp"

#include <cmath>

#include "core/error.hpp"
#include "core/random.hpp"
#include "core/text.hpp"
#include "mpeg4/ibug68.hpp"
#include "synth/face_synth.hpp"

namespace fapbayes {

SyntheticSequence SynthesizeSequence(const Animation& a, const NeutralFace& face, const SequenceSynthOptions& options) {
  if (!(options.noise >= 0) || !(options.face_size > 0)) throw UsageError("the noise must be >= 0 pixels and the face size > 0");
  Random rng(options.seed);
  FaceOptions fo;
  fo.face_size = options.face_size;
  SyntheticSequence s;
  s.neutral = SynthesizeNeutral(face, fo, rng);
  s.neutral.source = "synthetic neutral";
  const Eigen::Vector2d centre = s.neutral.points.rowwise().mean();
  const auto T = static_cast<std::size_t>(a.values.rows());
  for (std::size_t f = 0; f < T; ++f) {
    const double t = static_cast<double>(f) / a.fps;
    LandmarkSet frame = ApplyFaps(s.neutral, a.faps, a.values.row(static_cast<Eigen::Index>(f)).transpose());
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
    s.frames.push_back(std::move(frame));
    s.times.push_back(t);
    s.truth.push_back(a.key_emotions[second ? seg + 1 : seg]);
    s.truth_intensity.push_back(a.key_intensities[second ? seg + 1 : seg]);
    s.in_transition.push_back(a.progress[f] >= 0.25 && a.progress[f] <= 0.75 && a.key_emotions[seg] != a.key_emotions[std::min(seg + 1, a.key_emotions.size() - 1)]);
  }
  return s;
}

std::string FormatSequenceCsv(const SyntheticSequence& s) {
  std::string out = "frame, face_id, timestamp, confidence, success";
  for (int k = 0; k < kNumIbugPoints; ++k) out += ", x_" + std::to_string(k);
  for (int k = 0; k < kNumIbugPoints; ++k) out += ", y_" + std::to_string(k);
  out += ", true_emotion, true_intensity, in_transition\n";
  for (std::size_t f = 0; f < s.frames.size(); ++f) {
    out += std::to_string(f + 1) + ", 0, " + FormatNumber(s.times[f]) + ", 1, 1";
    for (int k = 0; k < kNumIbugPoints; ++k) out += ", " + FormatNumber(s.frames[f].points(0, k));
    for (int k = 0; k < kNumIbugPoints; ++k) out += ", " + FormatNumber(s.frames[f].points(1, k));
    out += ", " + std::string(Name(s.truth[f])) + ", " + std::string(Name(s.truth_intensity[f])) + ", " + (s.in_transition[f] ? "1" : "0") + "\n";
  }
  return out;
}

}  // namespace fapbayes

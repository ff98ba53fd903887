#include "synth/animation.hpp"

#include <cmath>

#include "core/error.hpp"
#include "core/text.hpp"
#include "synth/sampler.hpp"

namespace fapbayes {

std::vector<KeyFrame> ParseScript(const std::string& text, const std::string& where) {
  std::vector<KeyFrame> keys;
  std::size_t line_no = 0;
  const bool multi_line = text.find('\n') != std::string::npos;
  for (std::string_view line : SplitLines(text)) {
    ++line_no;
    const auto hash = line.find('#');
    if (hash != std::string_view::npos) line = line.substr(0, hash);
    for (std::string_view token : SplitWhitespace(line)) {
      const Location at{where, multi_line ? line_no : 0};
      const std::string k = "key frame " + std::to_string(keys.size() + 1) + " " + Quote(token) + ": ";
      const auto atsign = token.find('@');
      if (atsign == std::string_view::npos) Fail(at, k + "expected emotion[:intensity]@seconds, found no '@'");
      std::string_view label = token.substr(0, atsign);
      KeyFrame key;
      key.text = std::string(token);
      key.time = ParseDouble(token.substr(atsign + 1), at, "a time in seconds after '@' in " + Quote(token));
      const auto colon = label.find(':');
      if (colon != std::string_view::npos) {
        const auto intensity = ParseIntensity(label.substr(colon + 1));
        if (!intensity || *intensity == Intensity::kUnknown || label.substr(colon + 1).empty()) {
          Fail(at, k + "expected the intensity mild or strong, found " + Quote(label.substr(colon + 1)));
        }
        key.intensity = intensity;
        label = label.substr(0, colon);
      }
      if (ToLower(label) != "neutral") {
        key.emotion = ParseEmotion(label);
        if (!key.emotion) Fail(at, k + "expected an emotion (" + EmotionNameList() + "), found " + Quote(label));
      } else if (key.intensity) {
        Fail(at, k + "neutral has no intensity");
      }
      if (key.time < 0) Fail(at, k + "expected a time >= 0");
      if (!keys.empty() && !(key.time > keys.back().time)) {
        Fail(at, k + "times must increase: " + FormatNumber(key.time) + " s comes after " + FormatNumber(keys.back().time) + " s");
      }
      keys.push_back(key);
    }
  }
  if (keys.size() < 2) throw InputError(where, "expected at least 2 key frames, found " + std::to_string(keys.size()));
  return keys;
}

double Sigmoid::operator()(double u) const {
  const auto y = [&](double x) { return 1.0 / (1.0 + std::exp(-slope * (x + delay))); };
  const double y0 = y(-1.0), y1 = y(1.0);
  if (!(std::abs(y1 - y0) > 1e-12)) return u;  // a flat sigmoid: fall back to linear
  return (y(2.0 * u - 1.0) - y0) / (y1 - y0);
}

Animation Animate(const Model& model, const std::vector<KeyFrame>& keys, const AnimationOptions& options, const std::string& model_name) {
  if (!(options.fps > 0 && options.fps <= 1000)) throw UsageError("the frame rate must be in (0, 1000] frames per second");
  if (!(options.sigmoid.slope > 0)) throw UsageError("the sigmoid slope must be > 0");
  if (keys.size() < 2) throw UsageError("an animation needs at least 2 key frames");
  Animation a;
  a.faps = model.faps();
  a.fps = options.fps;
  Random rng(options.seed);
  std::vector<Eigen::VectorXd> key_values;
  for (const KeyFrame& k : keys) {
    a.key_times.push_back(k.time);
    a.key_labels.push_back(k.text);
    if (!k.emotion) {
      key_values.push_back(Eigen::VectorXd::Zero(model.num_faps()));
      a.key_emotions.push_back(Emotion::kNeutral);
      a.key_intensities.push_back(Intensity::kNone);
      continue;
    }
    Intensity i = k.intensity ? *k.intensity : model.HasIntensity(Intensity::kStrong) ? Intensity::kStrong : Intensity::kMild;
    a.key_emotions.push_back(*k.emotion);
    a.key_intensities.push_back(i);
    const FapDistribution d = DistributionFor(model, *k.emotion, options.gender, i, model_name);
    key_values.push_back(options.sample ? SampleFaps(d, rng, false) : d.mean);
  }
  const auto frames = static_cast<Eigen::Index>(std::floor(keys.back().time * options.fps + 1e-9)) + 1;
  if (frames > 10'000'000) throw UsageError("the animation would have more than 10000000 frames");
  a.values.resize(frames, model.num_faps());
  a.segment.assign(static_cast<std::size_t>(frames), 0);
  a.progress.assign(static_cast<std::size_t>(frames), 0.0);
  std::size_t seg = 0;
  for (Eigen::Index f = 0; f < frames; ++f) {
    const double t = static_cast<double>(f) / options.fps;
    if (t <= keys.front().time) {
      a.values.row(f) = key_values.front().transpose();
      continue;
    }
    while (seg + 2 < keys.size() && t > keys[seg + 1].time) ++seg;
    const double t0 = keys[seg].time, t1 = keys[seg + 1].time;
    const double u = std::min(1.0, std::max(0.0, (t - t0) / (t1 - t0)));
    const double s = options.sigmoid(u);
    a.values.row(f) = (key_values[seg] + s * (key_values[seg + 1] - key_values[seg])).transpose();
    a.segment[static_cast<std::size_t>(f)] = seg;
    a.progress[static_cast<std::size_t>(f)] = s;
  }
  return a;
}

FapFrame ToFapFrame(const Animation& animation, std::size_t f) {
  FapFrame frame;
  frame.number = static_cast<long long>(f);
  for (std::size_t k = 0; k < animation.faps.size(); ++k) {
    const int fap = animation.faps[k];
    if (fap < 3 || fap > 68) continue;
    frame.mask[static_cast<std::size_t>(fap - 1)] = true;
    frame.values[static_cast<std::size_t>(fap - 1)] = animation.values(static_cast<Eigen::Index>(f), static_cast<Eigen::Index>(k));
  }
  return frame;
}

FapAnimation ToFapAnimation(const Animation& animation, const std::string& name) {
  FapAnimation out;
  out.name = name;
  out.fps = animation.fps;
  for (Eigen::Index f = 0; f < animation.values.rows(); ++f) out.frames.push_back(ToFapFrame(animation, static_cast<std::size_t>(f)));
  return out;
}

}  // namespace fapbayes

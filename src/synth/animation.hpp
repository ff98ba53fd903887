// Animations between emotions (paper, section 4.3): key frames, each an
// emotion (or neutral) at a time, joined by sigmoid transitions (eq. 3).
//
// Script: key frames "emotion[:intensity]@seconds", e.g.
//   neutral@0 joy:strong@1.0 surprise:mild@2.5 neutral@4
// Times strictly increase from >= 0. A key's FAP vector is the model's
// means for that emotion, gender and intensity (or a draw from its cells);
// neutral is all zeros.
//
// Transition from key (t0, v0) to (t1, v1): u = (t - t0) / (t1 - t0), x =
// 2u - 1 in [-1, 1], y = 1 / (1 + exp(-a (x + b))) (a = slope, b = delay),
// rescaled so the transition starts exactly at v0 and ends exactly at v1:
// v = v0 + (v1 - v0) (y(x) - y(-1)) / (y(1) - y(-1)).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/labels.hpp"
#include "model/model.hpp"
#include "synth/fap_file.hpp"
#include "core/random.hpp"

namespace fapbayes {

struct KeyFrame {
  std::optional<Emotion> emotion;  // nullopt = neutral
  std::optional<Intensity> intensity;
  double time = 0;  // seconds
  std::string text; // as written, for messages
};

// `where` names the script in errors (a file, or "key frames"); each token is
// located by its line (for files) and its position.
std::vector<KeyFrame> ParseScript(const std::string& text, const std::string& where);

struct Sigmoid {
  double slope = 8.0;  // a
  double delay = 0.0;  // b
  // The rescaled transition at u in [0, 1]: 0 at u = 0, 1 at u = 1.
  double operator()(double u) const;
};

struct AnimationOptions {
  double fps = 25;
  Sigmoid sigmoid;
  Gender gender = Gender::kUnknown;
  bool sample = false;  // draw each key from the model instead of its means
  std::uint64_t seed = 1;
  std::string name = "fapbayes";
};

struct Animation {
  std::vector<int> faps;          // the model's FAP columns
  Eigen::MatrixXd values;         // frames x FAPs, FAPU
  std::vector<double> key_times;  // seconds
  std::vector<std::string> key_labels;
  double fps = 25;
  // Per frame: the transition it is in (keys segment and segment + 1) and
  // how far (the rescaled sigmoid, 0 at the first key, 1 at the second).
  std::vector<std::size_t> segment;
  std::vector<double> progress;
  // The classes and intensities of the keys (neutral: kNeutral, none).
  std::vector<Emotion> key_emotions;
  std::vector<Intensity> key_intensities;
};

// Throws InputError (naming `model_name`) when the model lacks a key's cell.
// A key without an intensity uses strong when the model has it, else mild.
Animation Animate(const Model& model, const std::vector<KeyFrame>& keys, const AnimationOptions& options, const std::string& model_name);

// The .fap file of an animation: every frame masks the model's FAPs.
FapAnimation ToFapAnimation(const Animation& animation, const std::string& name);
// Frame f of it (WriteFapFile streams an animation with it).
FapFrame ToFapFrame(const Animation& animation, std::size_t f);

}  // namespace fapbayes

// Writing predictions: one row per sample with its id, true emotion (empty
// when unknown), predicted emotion and intensity, and the posterior of each
// of the six emotions. Formats: an aligned text table, CSV, JSON Lines.
#pragma once

#include <optional>
#include <ostream>
#include <string>

#include "classify/classifier.hpp"

namespace fapbayes {

enum class PredictionFormat { kTable, kCsv, kJsonl };
PredictionFormat ParsePredictionFormat(const std::string& name);  // table, csv, jsonl

class PredictionWriter {
 public:
  PredictionWriter(std::ostream& out, PredictionFormat format);
  void Write(const std::string& id, std::optional<Emotion> truth, const Prediction& p);

 private:
  std::ostream& out_;
  PredictionFormat format_;
};

}  // namespace fapbayes

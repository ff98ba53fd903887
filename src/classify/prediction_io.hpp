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

// Posteriors in CSV and JSON Lines have `precision` significant digits
// (default 6: a posterior is not known to 17); 0 writes the shortest text
// that reads back as the same double. The table shows 3 decimals.
class PredictionWriter {
 public:
  PredictionWriter(std::ostream& out, PredictionFormat format, int precision = 6);
  void Write(const std::string& id, std::optional<Emotion> truth, const Prediction& p);

 private:
  void AppendNumber(double v);
  std::ostream& out_;
  PredictionFormat format_;
  int precision_;
  std::string line_;  // reused for every row
};

}  // namespace fapbayes
